#include "framefield/warp2d/live_warp.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include "framefield/core/error.h"
#include "framefield/field/frame_field_interpolation.h"
#include "framefield/field/frame_field_interpolation_moving.h"
#include "framefield/warp2d/detail/accuracy_rounds.h"

namespace framefield {
namespace {

using Clock = std::chrono::steady_clock;

struct Request {
  ConstraintSet set;
  LiveEdit edit = LiveEdit::commit;
  std::uint64_t revision = 0;
  bool refine = false;  ///< go on from the capped preview of the same revision
};

/// What a triangulation was built on: the outlines and the pins.
struct MeshKey {
  std::vector<std::vector<Vec2>> outlines;
  std::vector<Vec2> pins;
  bool operator==(const MeshKey& o) const { return outlines == o.outlines && pins == o.pins; }
};

/// What a FrameDeformer was factored for on a given mesh.
struct DeformerKey {
  std::vector<int> weighted;
  std::vector<int> pin_vertices;
  bool operator==(const DeformerKey& o) const {
    return weighted == o.weighted && pin_vertices == o.pin_vertices;
  }
};

/// Largest and signed smallest singular value of a 2 x 2 matrix (a reflection gives a
/// negative smallest one).
std::pair<double, double> signed_singular_pair(const Mat2& M) {
  const double a = M(0, 0), b = M(0, 1), c = M(1, 0), d = M(1, 1);
  const double big = 0.5 * (std::hypot(a + d, c - b) + std::hypot(a - d, b + c));
  const double det = a * d - b * c;
  return {big, big > 0.0 ? det / big : 0.0};
}

/// Columns: the face basis vectors B1, B2 in image coordinates.
Mat2 face_basis(const TriMesh& mesh, int f) {
  Mat2 B;
  B << mesh.B1(f, 0), mesh.B2(f, 0), mesh.B1(f, 1), mesh.B2(f, 1);
  return B;
}

}  // namespace

struct LiveWarp::Impl {
  double width = 0.0, height = 0.0;
  LiveWarpOptions options;

  mutable std::mutex mutex;
  mutable std::condition_variable changed;
  std::optional<Request> pending;
  bool busy = false;
  bool quit = false;
  std::uint64_t last_revision = 0;
  std::uint64_t published = 0;
  std::shared_ptr<const LiveResult> latest;
  std::atomic<std::uint64_t> newest{0};
  std::atomic<bool> stopping{false};

  // Worker state (touched only by the worker thread).
  std::shared_ptr<const TriMesh> mesh;
  std::optional<MeshKey> mesh_key;
  std::unique_ptr<FrameDeformer> deformer;
  std::optional<DeformerKey> deformer_key;
  /// The interpolation factored for the constrained faces of the last solve on `mesh`:
  /// while a drag changes only values, the field costs one back-substitution.
  std::unique_ptr<FrameFieldInterpolator> interpolator;
  /// A drag that moves the constrained faces: one pattern for every set of faces on
  /// `mesh`, so the preview's field costs a numeric refactorisation (commits use
  /// `interpolator`, the batch path).
  std::unique_ptr<MovingFrameFieldInterpolator> moving;
  MatXd positions;  // the last deformed positions on `mesh`
  std::uint64_t solving = 0;
  int iterations = 0;
  int cap = 0;  // iterations after which this solve stops (0: none)

  std::thread worker;

  static void on_iteration(const char*, double, void* user) {
    Impl* self = static_cast<Impl*>(user);
    ++self->iterations;
    const bool overtaken = self->newest.load() > self->solving &&
                           self->iterations >= self->options.preview_iterations;
    const bool capped = self->cap > 0 && self->iterations >= self->cap;
    if ((self->stopping.load() || overtaken || capped) && self->deformer) self->deformer->request_stop();
  }

  void run() {
    for (;;) {
      Request request;
      {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] { return quit || pending.has_value(); });
        if (quit) return;
        request = std::move(*pending);
        pending.reset();
        busy = true;
      }
      std::shared_ptr<LiveResult> result = solve(request);
      {
        std::lock_guard<std::mutex> lock(mutex);
        // A capped drag preview that nothing newer replaces is refined next.
        if (!result->complete && result->error.empty() && request.edit == LiveEdit::drag &&
            !request.refine && !pending && !quit)
          pending = Request{std::move(request.set), LiveEdit::drag, request.revision, true};
        latest = std::move(result);
        ++published;
        busy = false;
      }
      changed.notify_all();
    }
  }

  std::shared_ptr<LiveResult> failure(const Request& request, const std::string& message) {
    auto r = std::make_shared<LiveResult>();
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (latest) *r = *latest;  // keep showing the last good geometry
    }
    r->revision = request.revision;
    r->complete = true;
    r->error = message;
    // The stages may be half-built: start over on the next request.
    deformer.reset();
    deformer_key.reset();
    return r;
  }

  std::shared_ptr<LiveResult> solve(const Request& request) {
    const auto t0 = Clock::now();
    try {
      auto r = std::make_shared<LiveResult>();
      r->revision = request.revision;
      // The set exactly as the saved file would give it back (and validated like one).
      const std::string source =
          request.set.source.empty() ? std::string("constraints") : request.set.source;
      const ConstraintSet set =
          parse_constraints(constraints_to_json(request.set), source, width, height);

      // Triangulation: kept during a drag; redone on a commit that changed its input.
      bool fresh = false;
      const auto retriangulate = [&](MeshKey key) {
        mesh = std::make_shared<const TriMesh>(
            triangulate_image(width, height, key.outlines, set.pins, options.warp.triangulate));
        mesh_key = std::move(key);
        deformer.reset();
        deformer_key.reset();
        interpolator.reset();
        moving.reset();
        fresh = true;
      };
      if (!mesh || request.edit == LiveEdit::commit) {
        MeshKey key{constraint_outlines(set, width, height), set.pins};
        if (!mesh || !mesh_key || !(key == *mesh_key)) retriangulate(std::move(key));
      }
      FaceStretch stretch;
      try {
        stretch = assign_constraints(*mesh, set, width, height);
      } catch (const InvalidInput&) {
        // A pin dragged away from every vertex: only a new mesh can hold it.
        retriangulate(MeshKey{constraint_outlines(set, width, height), set.pins});
        stretch = assign_constraints(*mesh, set, width, height);
      }
      r->retriangulated = fresh;
      r->mesh = mesh;

      // Field (as solve_warp).
      if (stretch.faces.empty()) {
        r->field = identity_frame_field(mesh->num_faces());
      } else {
        const FrameConstraints fc = frame_constraints_from_stretch(*mesh, stretch);
        if (interpolator && interpolator->faces() == fc.faces) {
          r->field = interpolator->interpolate(fc.frames);
        } else if (request.edit == LiveEdit::drag) {
          if (!moving)
            moving = std::make_unique<MovingFrameFieldInterpolator>(mesh, options.warp.interpolation);
          r->field = moving->interpolate(fc);
        } else {
          interpolator =
              std::make_unique<FrameFieldInterpolator>(*mesh, fc.faces, options.warp.interpolation);
          r->field = interpolator->interpolate(fc.frames);
        }
      }

      // Deformer (as solve_warp: user pins first, then the border's, each vertex once).
      DeformerKey key;
      for (size_t i = 0; i < stretch.faces.size(); ++i)
        if (stretch.item[i] >= 0) key.weighted.push_back(stretch.faces[i]);
      std::vector<Pin> pins;
      auto add_pin = [&](int v) {
        for (const Pin& p : pins)
          if (p.vertex == v) return;
        pins.push_back({v, mesh->V.row(v).transpose()});
        key.pin_vertices.push_back(v);
      };
      for (int v : stretch.pin_vertex) add_pin(v);
      for (int v : stretch.border_vertices) add_pin(v);
      bool from_rest = fresh;
      bool kept_weights = false;
      if (deformer && deformer_key && !(key == *deformer_key) && request.edit == LiveEdit::drag &&
          key.pin_vertices == deformer_key->pin_vertices) {
        // A drag moved the faces under a region: the preview keeps the weights (and the
        // factorisation); the commit re-weights.
        deformer->set_field(r->field);
        kept_weights = true;
      } else if (deformer && deformer_key && !(key == *deformer_key)) {
        // Same mesh, other weighted faces or pins: the matrices keep their pattern, so the
        // deformer is refactored numerically rather than built again.
        try {
          if (key.pin_vertices != deformer_key->pin_vertices) deformer->set_pins(pins);
          if (key.weighted != deformer_key->weighted) {
            VecXd weights = VecXd::Ones(mesh->num_faces());
            for (int f : key.weighted) weights[f] = options.warp.deform.fidelity;
            deformer->set_face_weights(weights);
          }
          deformer->set_field(r->field);
          deformer_key = key;
          r->refactored = true;
        } catch (const std::exception&) {
          deformer.reset();  // an unusable deformer is built afresh below
        }
      }
      if (!kept_weights && (!deformer || !deformer_key || !(key == *deformer_key))) {
        DeformOptions o = options.warp.deform;
        o.progress = &Impl::on_iteration;
        o.progress_user = this;
        deformer = std::make_unique<FrameDeformer>(*mesh, r->field, key.weighted, pins, o);
        deformer_key = std::move(key);
        r->refactored = true;
      } else if (!kept_weights && !r->refactored) {
        deformer->set_field(r->field);
      }
      if (positions.rows() != mesh->num_vertices()) from_rest = true;

      solving = request.revision;
      iterations = 0;
      cap = request.edit == LiveEdit::drag && !request.refine ? options.drag_iterations : 0;
      r->refined = request.refine;
      DeformResult d;
      if (from_rest) {
        d = deformer->solve();
      } else {
        try {
          d = deformer->solve(positions);
        } catch (const InvalidInput&) {
          d = deformer->solve();  // the last result does not suit this mesh's pins
        }
      }
      if (request.edit == LiveEdit::commit && d.status != DeformStatus::stopped)
        // As solve_warp: an item the fold-free solve left above 6% gets the accuracy
        // rounds, so a finished edit shows what framewarp writes for the saved file.
        detail::run_accuracy_rounds(*mesh, r->field, stretch, set.items.size(),
                                    deformer_key->weighted, pins, options.warp.deform, d);
      positions = d.V;
      r->complete = d.status != DeformStatus::stopped;
      r->status = d.status;
      r->iterations = d.iterations;
      r->E_d = d.E_d;
      r->flipped_triangles = d.flipped_triangles;
      r->deformed = std::move(d.V);
      describe(*r, set, stretch);
      r->seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      return r;
    } catch (const std::exception& e) {
      auto r = failure(request, e.what());
      r->seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      return r;
    }
  }

  /// Per-face frames, errors and owners, and the per-item errors (as solve_warp's
  /// ConstraintReport::direction_error).
  void describe(LiveResult& r, const ConstraintSet& set, const FaceStretch& stretch) const {
    const TriMesh& m = *r.mesh;
    const int nf = m.num_faces();
    r.frame_u.resize(nf, 2);
    r.frame_v.resize(nf, 2);
    r.warped_u.resize(nf, 2);
    r.warped_v.resize(nf, 2);
    r.face_error.resize(nf);
    r.face_item.assign(nf, -1);
    std::vector<Mat2> jacobians(nf);
    for (int f = 0; f < nf; ++f) {
      const Mat2 frame = face_basis(m, f) * r.field.frame(f);
      const Mat2 J = image_jacobian(m, r.deformed, f);
      const Mat2 moved = J * frame;
      jacobians[f] = J;
      r.frame_u.row(f) = frame.col(0).transpose();
      r.frame_v.row(f) = frame.col(1).transpose();
      r.warped_u.row(f) = moved.col(0).transpose();
      r.warped_v.row(f) = moved.col(1).transpose();
      const auto [hi, lo] = signed_singular_pair(moved);
      r.face_error[f] = std::hypot(hi - 1.0, std::abs(lo) - 1.0);
    }
    const size_t items = set.items.size();
    r.item_error.assign(items, 0.0);
    r.item_faces.assign(items, 0);
    std::vector<double> area(items, 0.0);
    for (size_t i = 0; i < stretch.faces.size(); ++i) {
      const int item = stretch.item[i];
      if (item < 0) continue;
      const int f = stretch.faces[i];
      r.face_item[f] = item;
      const double a = m.area(f);
      area[item] += a;
      r.item_faces[item] += 1;
      r.item_error[item] += a * direction_error(jacobians[f], stretch.stretch[i]);
    }
    for (size_t k = 0; k < items; ++k)
      if (area[k] > 0.0) r.item_error[k] /= area[k];
  }
};

LiveWarp::LiveWarp(double width, double height, const LiveWarpOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (!(width >= 1.0) || !(height >= 1.0) || !std::isfinite(width) || !std::isfinite(height))
    throw InvalidInput("LiveWarp: image size must be at least 1 x 1 pixels");
  options.validate();
  impl_->width = width;
  impl_->height = height;
  impl_->options = options;
  impl_->worker = std::thread([this] { impl_->run(); });
}

LiveWarp::~LiveWarp() {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->quit = true;
  }
  impl_->stopping = true;
  impl_->changed.notify_all();
  if (impl_->worker.joinable()) impl_->worker.join();
}

std::uint64_t LiveWarp::submit(const ConstraintSet& constraints, LiveEdit edit) {
  std::uint64_t revision = 0;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (impl_->pending && impl_->pending->edit == LiveEdit::commit) edit = LiveEdit::commit;
    revision = ++impl_->last_revision;
    impl_->pending = Request{constraints, edit, revision};
    impl_->newest = revision;
  }
  impl_->changed.notify_all();
  return revision;
}

std::shared_ptr<const LiveResult> LiveWarp::latest() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->latest;
}

std::uint64_t LiveWarp::revision() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->last_revision;
}

bool LiveWarp::idle() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return !impl_->pending && !impl_->busy;
}

bool LiveWarp::wait_idle(double timeout_seconds) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->changed.wait_for(lock, std::chrono::duration<double>(timeout_seconds),
                                 [&] { return !impl_->pending && !impl_->busy; });
}

std::uint64_t LiveWarp::published() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->published;
}

double LiveWarp::width() const { return impl_->width; }
double LiveWarp::height() const { return impl_->height; }

Image render_constraints_warp(const Image& source, const ConstraintSet& constraints,
                              const WarpOptions& options) {
  const double w = static_cast<double>(source.width), h = static_cast<double>(source.height);
  WarpSolution solution = solve_warp(w, h, constraints, options);
  const Canvas canvas = warp_canvas(solution, options.canvas);
  Image out = render_warp(source, solution, canvas, options.resample);
  out.icc_profile = source.icc_profile;
  return out;
}

}  // namespace framefield
