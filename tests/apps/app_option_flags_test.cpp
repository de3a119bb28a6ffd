// The command lines refuse exactly what the library's options refuse (each options
// struct's validate(), called after parsing), with a usage error (exit code 1) that names
// the user's flag, not the struct's field.

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "app_runner.h"

using framefield::test::Outcome;
using framefield::test::run_app;

namespace {

const std::string kMeshes = std::string(FRAMEFIELD_SOURCE_DIR) + "/meshes";

// Runs the app, expects exit code 1 and a message that names `flag`, the range and the value.
void expect_flag_refused(const std::string& app, const std::string& args,
                         const std::string& flag) {
  const Outcome r = run_app(app, args);
  EXPECT_EQ(r.code, 1) << args << ": " << r.err;
  EXPECT_NE(r.err.find(flag + ": must be"), std::string::npos) << args << ": " << r.err;
  EXPECT_NE(r.err.find("got"), std::string::npos) << args << ": " << r.err;
  EXPECT_EQ(r.err.find("options."), std::string::npos) << "names the field: " << r.err;
}

}  // namespace

TEST(AppOptionFlags, FramequadNamesTheFlagOfEachStage) {
  const std::string field = kMeshes + "/hand.off --curvature --field-only";
  const std::string quads = kMeshes + "/hand.off --curvature -o never_written.obj";
  const std::pair<std::string, std::string> cases[] = {
      {field + " --anisotropy 1.5", "--anisotropy"},          // CurvatureConstraintOptions
      {field + " --pitch 90", "--pitch"},                     // HatchRenderOptions
      {field + " --yaw inf", "--yaw"},                        //
      {field + " --size 8", "--size"},                        //
      {quads + " --quads 0.5", "--quads"},                    // RemeshOptions
      {quads + " --edge-length -1", "--edge-length"},         //
      {quads + " --cross-margin -1", "--cross-margin"},       //
      {quads + " --cross-margin nan", "--cross-margin"},      //
      {quads + " --stiffening-rounds 101", "--stiffening-rounds"},  // IntegerGridOptions
      {quads + " --singular-fan-weight 0.5", "--singular-fan-weight"},
  };
  for (const auto& [args, flag] : cases) expect_flag_refused("framequad", args, flag);
}

TEST(AppOptionFlags, FramequadAcceptsTheLibraryRangesEnds) {
  // The ends of the library's ranges pass the command line's checks: the runs then stop
  // on the missing mesh (exit code 2), not on a flag (1).
  const std::string none = kMeshes + "/no_such_mesh.off --curvature";
  EXPECT_EQ(run_app("framequad", none + " --field-only --anisotropy 1 --pitch 89.5").code, 2);
  EXPECT_EQ(run_app("framequad", none + " -o never_written.obj --quads 1e8").code, 2);
  EXPECT_EQ(run_app("framequad", none + " -o never_written.obj --cross-margin 1000").code, 2);
  EXPECT_EQ(run_app("framequad", none + " -o never_written.obj --stiffening-rounds 100").code, 2);
}

TEST(AppOptionFlags, FramewarpNamesMaxPixels) {
  expect_flag_refused("framewarp", "in.png -c c.json -o o.png --max-pixels 0", "--max-pixels");
  expect_flag_refused("framewarp", "in.png -c c.json -o o.png --max-pixels -5", "--max-pixels");
}
