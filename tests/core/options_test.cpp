// The validate() of every options struct: each range at its ends, NaN, the field named, and
// the library calling it at entry.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "framefield/core/detail/option_checks.h"
#include "framefield/core/error.h"
#include "framefield/core/primitives.h"
#include "framefield/deform/frame_deformer.h"
#include "framefield/field/frame_field_interpolation.h"
#include "framefield/warp2d/frame_warp.h"
#include "framefield/warp2d/resample.h"
#include "framefield/warp2d/triangulate.h"
#include "option_test_util.h"

using namespace framefield;
using test::refused;
using test::refused_field;

namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

}  // namespace

TEST(Options, InvalidOptionNamesTheStructTheFieldTheRangeAndTheValue) {
  const InvalidOption e("DeformOptions", "lambda", "must be finite and >= 0", "-1");
  EXPECT_STREQ(e.what(), "DeformOptions: options.lambda must be finite and >= 0, got -1");
  EXPECT_EQ(e.owner(), "DeformOptions");
  EXPECT_EQ(e.field(), "lambda");
  EXPECT_EQ(e.requirement(), "must be finite and >= 0");
  EXPECT_EQ(e.got(), "-1");
  const InvalidInput& base = e;  // caught as InvalidInput by every existing handler
  EXPECT_NE(std::string(base.what()).find("options.lambda"), std::string::npos);
}

TEST(Options, TheChecksHoldAtTheirEnds) {
  using namespace detail;
  EXPECT_NO_THROW(require_at_least("O", "f", 0.0, 0.0));
  EXPECT_THROW(require_at_least("O", "f", -1e-300, 0.0), InvalidOption);
  EXPECT_THROW(require_at_least("O", "f", kInf, 0.0), InvalidOption);
  EXPECT_NO_THROW(require_above("O", "f", 1e-300, 0.0));
  EXPECT_THROW(require_above("O", "f", 0.0, 0.0), InvalidOption);
  EXPECT_NO_THROW(require_in("O", "f", 20.7, 0.0, 20.7));
  EXPECT_THROW(require_in("O", "f", kNan, 0.0, 20.7), InvalidOption);
  EXPECT_NO_THROW(require_above_at_most("O", "f", 1.0, 0.0, 1.0));
  EXPECT_THROW(require_above_at_most("O", "f", 0.0, 0.0, 1.0), InvalidOption);
  EXPECT_NO_THROW(require_at_least_below("O", "f", -1.0, -1.0, 1.0));
  EXPECT_THROW(require_at_least_below("O", "f", 1.0, -1.0, 1.0), InvalidOption);
  EXPECT_THROW(require_at_least_below("O", "f", kNan, -1.0, 1.0), InvalidOption);
  EXPECT_NO_THROW(require_between("O", "f", 89.99, -90.0, 90.0));
  EXPECT_THROW(require_between("O", "f", -90.0, -90.0, 90.0), InvalidOption);
  EXPECT_THROW(require_between("O", "f", kNan, -90.0, 90.0), InvalidOption);
  EXPECT_NO_THROW(require_finite("O", "f", -1e300));
  EXPECT_THROW(require_finite("O", "f", kInf), InvalidOption);
  EXPECT_THROW(require_finite("O", "f", kNan), InvalidOption);
  try {
    require_int_in("O", "f", 0, 1, std::numeric_limits<long long>::max());
    ADD_FAILURE() << "no throw";
  } catch (const InvalidOption& e) {
    EXPECT_EQ(e.requirement(), "must be >= 1");
  }
  EXPECT_NO_THROW(require_int_in("O", "f", 1, 1));
  try {
    require_int_in("O", "f", 0, 1);
    ADD_FAILURE() << "no throw";
  } catch (const InvalidOption& e) {
    EXPECT_EQ(e.requirement(), "must be >= 1");
  }
  try {
    require_in("O", "min_angle_deg", 25.0, 0.0, 20.7);
    ADD_FAILURE() << "no throw";
  } catch (const InvalidOption& e) {
    EXPECT_STREQ(e.what(), "O: options.min_angle_deg must be in [0, 20.7], got 25");
  }
}

TEST(Options, DeformOptionsRanges) {
  const DeformOptions d;
  EXPECT_NO_THROW(d.validate());
  EXPECT_NO_THROW(image_deform_defaults().validate());
  using O = DeformOptions;
  EXPECT_EQ(refused(d, [](O& o) { o.lambda = 0.0; }), "(none)");
  EXPECT_EQ(refused(d, [](O& o) { o.lambda = -1e-9; }), "lambda");
  EXPECT_EQ(refused(d, [](O& o) { o.lambda = kNan; }), "lambda");
  EXPECT_EQ(refused(d, [](O& o) { o.max_iterations = 0; }), "(none)");
  EXPECT_EQ(refused(d, [](O& o) { o.max_iterations = 1000000; }), "(none)");
  EXPECT_EQ(refused(d, [](O& o) { o.max_iterations = -1; }), "max_iterations");
  EXPECT_EQ(refused(d, [](O& o) { o.max_iterations = 1000001; }), "max_iterations");
  EXPECT_EQ(refused(d, [](O& o) { o.tolerance = 0.0; }), "(none)");
  EXPECT_EQ(refused(d, [](O& o) { o.tolerance = -1e-3; }), "tolerance");
  EXPECT_EQ(refused(d, [](O& o) { o.tolerance = kNan; }), "tolerance");
  EXPECT_EQ(refused(d, [](O& o) { o.fidelity = 1e-9; }), "(none)");
  EXPECT_EQ(refused(d, [](O& o) { o.fidelity = 0.0; }), "fidelity");
  EXPECT_EQ(refused(d, [](O& o) { o.fidelity = kInf; }), "fidelity");
  EXPECT_EQ(refused(d, [](O& o) { o.perturbation = 0.0; }), "(none)");
  EXPECT_EQ(refused(d, [](O& o) { o.perturbation = -0.1; }), "perturbation");
  EXPECT_EQ(refused(d, [](O& o) { o.barrier_threshold = 1.0; }), "(none)");
  EXPECT_EQ(refused(d, [](O& o) { o.barrier_threshold = 0.0; }), "barrier_threshold");
  EXPECT_EQ(refused(d, [](O& o) { o.barrier_threshold = 1.01; }), "barrier_threshold");
  EXPECT_EQ(refused(d, [](O& o) { o.barrier_weight = 0.0; }), "barrier_weight");
  EXPECT_EQ(refused(d, [](O& o) { o.barrier_weight = kNan; }), "barrier_weight");
  EXPECT_EQ(refused(d, [](O& o) { o.lbfgs_memory = 1; }), "(none)");
  EXPECT_EQ(refused(d, [](O& o) { o.lbfgs_memory = 0; }), "lbfgs_memory");
  EXPECT_EQ(refused(d, [](O& o) { o.anderson_depth = 1; }), "(none)");
  EXPECT_EQ(refused(d, [](O& o) { o.anderson_depth = 0; }), "anderson_depth");
  EXPECT_EQ(refused(d, [](O& o) { o.pin_weight = 0.0; }), "pin_weight");
}

TEST(Options, TriangulateOptionsRanges) {
  const TriangulateOptions t;
  EXPECT_NO_THROW(t.validate());
  using O = TriangulateOptions;
  // One range for the library and the command line: [0, 20.7] degrees.
  EXPECT_EQ(refused(t, [](O& o) { o.min_angle_deg = 0.0; }), "(none)");
  EXPECT_EQ(refused(t, [](O& o) { o.min_angle_deg = 20.7; }), "(none)");
  EXPECT_EQ(refused(t, [](O& o) { o.min_angle_deg = -0.01; }), "min_angle_deg");
  EXPECT_EQ(refused(t, [](O& o) { o.min_angle_deg = 20.71; }), "min_angle_deg");
  EXPECT_EQ(refused(t, [](O& o) { o.min_angle_deg = kNan; }), "min_angle_deg");
  EXPECT_EQ(refused(t, [](O& o) { o.target_triangles = 0; }), "(none)");
  EXPECT_EQ(refused(t, [](O& o) { o.target_triangles = 5000000; }), "(none)");
  EXPECT_EQ(refused(t, [](O& o) { o.target_triangles = -1; }), "target_triangles");
  EXPECT_EQ(refused(t, [](O& o) { o.target_triangles = 5000001; }), "target_triangles");
}

TEST(Options, ResampleAndInterpolationOptionsRanges) {
  const ResampleOptions r;
  EXPECT_NO_THROW(r.validate());
  using R = ResampleOptions;
  EXPECT_EQ(refused(r, [](R& o) { o.threads = 1024; }), "(none)");
  EXPECT_EQ(refused(r, [](R& o) { o.threads = -1; }), "threads");
  EXPECT_EQ(refused(r, [](R& o) { o.threads = 1025; }), "threads");
  EXPECT_EQ(refused(r, [](R& o) { o.interpolation = Interpolation::lanczos; }), "(none)");
  EXPECT_EQ(refused(r, [](R& o) { o.interpolation = static_cast<Interpolation>(4); }),
            "interpolation");
  const InterpolationOptions i;
  EXPECT_NO_THROW(i.validate());
  EXPECT_EQ(refused(i, [](InterpolationOptions& o) { o.weights = static_cast<FaceWeights>(2); }),
            "weights");
}

TEST(Options, WarpOptionsNameTheNestedField) {
  const WarpOptions w;
  EXPECT_NO_THROW(w.validate());
  using O = WarpOptions;
  EXPECT_EQ(refused(w, [](O& o) { o.deform.lambda = -1.0; }), "deform.lambda");
  EXPECT_EQ(refused(w, [](O& o) { o.triangulate.min_angle_deg = 25.0; }),
            "triangulate.min_angle_deg");
  EXPECT_EQ(refused(w, [](O& o) { o.resample.threads = -2; }), "resample.threads");
  EXPECT_EQ(refused(w, [](O& o) { o.interpolation.weights = static_cast<FaceWeights>(9); }),
            "interpolation.weights");
  EXPECT_EQ(refused(w, [](O& o) { o.canvas = static_cast<WarpOptions::CanvasMode>(2); }), "canvas");
  O bad = w;
  bad.triangulate.min_angle_deg = 25.0;
  try {
    bad.validate();
    ADD_FAILURE() << "no throw";
  } catch (const InvalidOption& e) {
    EXPECT_STREQ(e.what(),
                 "WarpOptions: options.triangulate.min_angle_deg must be in [0, 20.7], got 25");
  }
}

TEST(Options, TheLibraryValidatesAtEntry) {
  TriangulateOptions t;
  t.min_angle_deg = 25.0;
  EXPECT_EQ(refused_field([&] { triangulate_image(10, 10, {}, {}, t); }), "min_angle_deg");

  const TriMesh m = make_grid(3, 3);
  FrameField field;
  field.theta = VecXd::Zero(m.num_faces());
  field.W.resize(m.num_faces(), 3);
  field.W.col(0).setOnes();
  field.W.col(1).setZero();
  field.W.col(2).setOnes();
  DeformOptions d;
  d.barrier_threshold = 0.0;
  EXPECT_EQ(refused_field([&] { FrameDeformer(m, field, {}, {}, d); }), "barrier_threshold");

  InterpolationOptions i;
  i.weights = static_cast<FaceWeights>(7);
  EXPECT_EQ(refused_field([&] { smooth_cross_field(m, {0}, {0.0}, i); }), "weights");

  WarpOptions w;
  w.deform.max_iterations = -1;
  EXPECT_EQ(refused_field([&] { solve_warp(10, 10, ConstraintSet{}, w); }),
            "deform.max_iterations");

  ResampleOptions r;
  r.threads = -1;
  const Image source(4, 4, 3, PixelType::u8);
  WarpMap map;
  map.width = map.height = 4;
  map.source_width = map.source_height = 4;
  map.xy.assign(32, 1.0f);
  EXPECT_EQ(refused_field([&] { apply_warp_map(source, map, r); }), "threads");
}
