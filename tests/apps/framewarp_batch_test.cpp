// framewarp over many images: outputs bit-identical to single runs whatever the number of
// jobs, output names from {stem} and friends, collisions refused before anything runs,
// --keep-going, failures in the middle, lists with blank lines and missing files,
// --skip-existing, and the cluster scripts' slicing (every file exactly once).

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app_runner.h"
#include "framefield/core/image.h"
#include "framefield/imageio/image_io.h"

namespace fs = std::filesystem;
namespace ff = framefield;

using namespace framefield::test;  // run_app, unique_name, Outcome

namespace {

Outcome framewarp(const std::string& args) { return run_app("framewarp", args); }

std::string scratch() {
  const std::string dir = fs::absolute(unique_name("dir")).string();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// `n` small pictures in dir/in: frame_<i>.png (64 x 48, each different), plus one of
/// another size (wide.png) when `other_size`.
std::vector<std::string> frames(const std::string& dir, int n, bool other_size = false) {
  fs::create_directories(dir + "/in");
  std::vector<std::string> paths;
  for (int i = 0; i < n; ++i) {
    ff::Image img(64, 48, 3, ff::PixelType::u8);
    for (std::size_t k = 0; k < img.data.size(); ++k)
      img.data[k] = static_cast<std::uint8_t>((k * 37 + i * 11) % 251);
    paths.push_back(dir + "/in/frame_" + std::to_string(i) + ".png");
    ff::write_image(paths.back(), img);
  }
  if (other_size) {
    ff::Image img(80, 40, 3, ff::PixelType::u8);
    for (std::size_t k = 0; k < img.data.size(); ++k) img.data[k] = static_cast<std::uint8_t>(k % 241);
    paths.push_back(dir + "/in/wide.png");
    ff::write_image(paths.back(), img);
  }
  return paths;
}

std::string magnify(const std::string& dir) {
  return write_text(dir + "/c.json",
                    R"({"version": 1, "constraints": [{"point": [30, 24], "radius": 10,
                        "scale": [1.5, 1.5]}]})");
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += " '" + x + "'";
  return s;
}

TEST(FramewarpBatch, OutputsAreBitIdenticalToSingleRunsForAnyNumberOfJobs) {
  const std::string dir = scratch();
  const auto in = frames(dir, 5, true);
  const std::string c = magnify(dir);
  for (const int jobs : {1, 8}) {
    const std::string out = dir + "/out" + std::to_string(jobs);
    fs::create_directories(out);
    const Outcome r = framewarp(joined(in) + " -c " + c + " -o '" + out + "/{stem}_w.png' --stats '" +
                                out + "/{stem}.json' --jobs " + std::to_string(jobs));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("6 images, 6 done, 0 failed"), std::string::npos) << r.err;
  }
  fs::create_directories(dir + "/single");
  for (const auto& p : in) {
    const std::string stem = fs::path(p).stem().string();
    const Outcome r = framewarp("'" + p + "' -c " + c + " -o '" + dir + "/single/" + stem + "_w.png'");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string single = bytes_of(dir + "/single/" + stem + "_w.png");
    ASSERT_FALSE(single.empty());
    EXPECT_EQ(single, bytes_of(dir + "/out1/" + stem + "_w.png")) << stem;
    EXPECT_EQ(single, bytes_of(dir + "/out8/" + stem + "_w.png")) << stem;
    EXPECT_TRUE(fs::exists(dir + "/out8/" + stem + ".json"));
  }
  fs::remove_all(dir);
}

TEST(FramewarpBatch, FieldsFillInEveryOutputAndTheConstraintsName) {
  const std::string dir = scratch();
  const auto in = frames(dir, 2);
  fs::create_directories(dir + "/c");
  for (int i = 0; i < 2; ++i)
    write_text(dir + "/c/frame_" + std::to_string(i) + ".json",
               R"({"version": 1, "constraints": [{"point": [30, 24], "radius": 10, "scale": [)" +
                   std::string(i == 0 ? "1.5, 1.5" : "0.7, 0.7") + "]}]}");
  const Outcome r = framewarp(joined(in) + " -c '" + dir + "/c/{stem}.json' -o '" + dir +
                              "/{index}_{name}' --mesh-out '" + dir + "/{stem}.obj' -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_TRUE(fs::exists(dir + "/0_frame_0.png"));
  EXPECT_TRUE(fs::exists(dir + "/1_frame_1.png"));
  EXPECT_TRUE(fs::exists(dir + "/frame_1.obj"));
  EXPECT_TRUE(fs::exists(dir + "/frame_1.mtl"));
  // Each image got its own constraints: frame_1 warped alone with c/frame_1.json is the same
  // picture, and not the one c/frame_0.json makes.
  ASSERT_EQ(framewarp("'" + in[1] + "' -c '" + dir + "/c/frame_1.json' -o '" + dir + "/alone1.png'").code, 0);
  ASSERT_EQ(framewarp("'" + in[1] + "' -c '" + dir + "/c/frame_0.json' -o '" + dir + "/alone0.png'").code, 0);
  EXPECT_EQ(bytes_of(dir + "/alone1.png"), bytes_of(dir + "/1_frame_1.png"));
  EXPECT_NE(bytes_of(dir + "/alone0.png"), bytes_of(dir + "/1_frame_1.png"));
  // An unknown field is a clear error.
  const Outcome bad = framewarp(joined(in) + " -c " + magnify(dir) + " -o '" + dir + "/{base}.png'");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("unknown field {base}"), std::string::npos) << bad.err;
  fs::remove_all(dir);
}

TEST(FramewarpBatch, CollisionsAreRefusedBeforeAnythingRuns) {
  const std::string dir = scratch();
  const auto in = frames(dir, 3);
  const std::string c = magnify(dir);
  fs::create_directories(dir + "/out");
  const Outcome same = framewarp(joined(in) + " -c " + c + " -o '" + dir + "/out/warped.png'");
  EXPECT_EQ(same.code, 2);
  EXPECT_NE(same.err.find("would both write"), std::string::npos) << same.err;
  EXPECT_NE(same.err.find("frame_0.png"), std::string::npos) << same.err;
  // The stats of one image onto the picture of another.
  const Outcome cross = framewarp(joined(in) + " -c " + c + " -o '" + dir + "/out/{stem}.png' --stats '" +
                                  dir + "/out/frame_{index}.png'");
  EXPECT_EQ(cross.code, 2);
  EXPECT_NE(cross.err.find("would both write"), std::string::npos) << cross.err;
  // An output onto an input of the batch.
  const Outcome onto = framewarp(joined(in) + " -c " + c + " -o '" + dir + "/in/frame_{index}.png'");
  EXPECT_EQ(onto.code, 2);
  EXPECT_NE(onto.err.find("is the input"), std::string::npos) << onto.err;
  EXPECT_TRUE(fs::is_empty(dir + "/out")) << "nothing may have run";
  fs::remove_all(dir);
}

TEST(FramewarpBatch, ABadImageStopsTheBatchOrIsSkippedWithKeepGoing) {
  const std::string dir = scratch();
  auto in = frames(dir, 4);
  write_text(dir + "/in/frame_2.png", "not a png at all");
  const std::string c = magnify(dir);
  fs::create_directories(dir + "/a");
  const Outcome kept = framewarp(joined(in) + " -c " + c + " -o '" + dir + "/a/{stem}.png' --keep-going -j 2");
  EXPECT_EQ(kept.code, 2) << kept.err;
  EXPECT_NE(kept.err.find("frame_2.png"), std::string::npos) << kept.err;
  EXPECT_NE(kept.err.find("4 images, 3 done, 1 failed"), std::string::npos) << kept.err;
  for (int i : {0, 1, 3}) EXPECT_TRUE(fs::exists(dir + "/a/frame_" + std::to_string(i) + ".png")) << i;
  EXPECT_FALSE(fs::exists(dir + "/a/frame_2.png"));

  fs::create_directories(dir + "/b");
  const Outcome stopped = framewarp(joined(in) + " -c " + c + " -o '" + dir + "/b/{stem}.png' -j 1");
  EXPECT_EQ(stopped.code, 2) << stopped.err;
  EXPECT_NE(stopped.err.find("stopped after"), std::string::npos) << stopped.err;
  EXPECT_NE(stopped.err.find("2 of 4 images done"), std::string::npos) << stopped.err;
  EXPECT_FALSE(fs::exists(dir + "/b/frame_3.png")) << "nothing starts after the failure";
  fs::remove_all(dir);
}

TEST(FramewarpBatch, AListWithBlankLinesCommentsAndMissingFiles) {
  const std::string dir = scratch();
  const auto in = frames(dir, 2);
  const std::string list = write_text(dir + "/list.txt", "# frames\n" + in[0] + "\n\n   \n" + in[1] +
                                                             "  \r\n" + dir + "/in/missing.png\n");
  const std::string c = magnify(dir);
  const Outcome r = framewarp("--list " + list + " -c " + c + " -o '" + dir + "/{stem}_w.png' --keep-going");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("missing.png"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("3 images, 2 done, 1 failed"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir + "/frame_1_w.png"));
  const Outcome empty = framewarp("--list " + write_text(dir + "/empty.txt", "\n# none\n") + " -c " + c +
                                  " -o '" + dir + "/{stem}.png'");
  EXPECT_EQ(empty.code, 2);
  EXPECT_NE(empty.err.find("holds no path"), std::string::npos) << empty.err;
  fs::remove_all(dir);
}

TEST(FramewarpBatch, SkipExistingResumesABatch) {
  const std::string dir = scratch();
  const auto in = frames(dir, 3);
  const std::string c = magnify(dir);
  ASSERT_EQ(framewarp("'" + in[0] + "' -c " + c + " -o '" + dir + "/frame_0_w.png'").code, 0);
  const auto before = fs::last_write_time(dir + "/frame_0_w.png");
  const Outcome r = framewarp(joined(in) + " -c " + c + " -o '" + dir + "/{stem}_w.png' --skip-existing");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("2 done, 0 failed, 1 skipped"), std::string::npos) << r.err;
  EXPECT_EQ(fs::last_write_time(dir + "/frame_0_w.png"), before);
  EXPECT_TRUE(fs::exists(dir + "/frame_2_w.png"));
  fs::remove_all(dir);
}

/// dir/list.txt naming `paths`, one a line.
std::string list_of(const std::string& dir, const std::vector<std::string>& paths) {
  std::string text;
  for (const auto& p : paths) text += p + "\n";
  return write_text(dir + "/list.txt", text);
}

/// Runs a script of scripts/ with `env` before it; its exit code.
int run_script(const std::string& env, const std::string& script, const std::string& args) {
  const std::string cmd = env + " bash '" + std::string(FRAMEFIELD_SOURCE_DIR) + "/scripts/" + script +
                          "' " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(FramewarpBatch, TheSlurmSlicesCoverEveryFileExactlyOnceAndResume) {
  const std::string dir = scratch();
  const auto in = frames(dir, 7);
  const std::string list = list_of(dir, in);
  const std::string c = magnify(dir);
  fs::create_directories(dir + "/out");
  const std::string bin = "FRAMEWARP='" + std::string(FRAMEFIELD_BIN_DIR) + "/framewarp'";
  for (int task = 0; task < 3; ++task) {
    const std::string env = bin + " SLURM_ARRAY_TASK_ID=" + std::to_string(task) +
                            " SLURM_ARRAY_TASK_COUNT=3";
    ASSERT_EQ(run_script(env, "warp_slurm.sh", list + " '" + dir + "/out/{stem}.png' -c " + c), 0);
  }
  std::set<std::string> made;
  for (const auto& e : fs::directory_iterator(dir + "/out")) made.insert(e.path().filename().string());
  EXPECT_EQ(made.size(), in.size());
  for (const auto& p : in) EXPECT_EQ(made.count(fs::path(p).stem().string() + ".png"), 1u) << p;
  // Run again: every output exists, nothing is redone.
  const auto before = fs::last_write_time(dir + "/out/frame_3.png");
  ASSERT_EQ(run_script(bin + " SLURM_ARRAY_TASK_ID=0 SLURM_ARRAY_TASK_COUNT=1", "warp_slurm.sh",
                       list + " '" + dir + "/out/{stem}.png' -c " + c),
            0);
  EXPECT_EQ(fs::last_write_time(dir + "/out/frame_3.png"), before);
  // Without the variables the script says what it needs.
  EXPECT_NE(run_script(bin, "warp_slurm.sh", list + " '" + dir + "/out/{stem}.png' -c " + c), 0);
  fs::remove_all(dir);
}

TEST(FramewarpBatch, TheGnuParallelScriptWarpsAListAndResumes) {
  if (std::system("command -v parallel > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "GNU parallel is not installed (scripts/setup.sh installs it)";
  const std::string dir = scratch();
  const auto in = frames(dir, 4);
  const std::string list = list_of(dir, in);
  const std::string c = magnify(dir);
  fs::create_directories(dir + "/out");
  const std::string bin = "FRAMEWARP='" + std::string(FRAMEFIELD_BIN_DIR) + "/framewarp'";
  ASSERT_EQ(run_script(bin, "warp_parallel.sh", list + " '" + dir + "/out/{stem}.png' -c " + c), 0);
  for (const auto& p : in)
    EXPECT_TRUE(fs::exists(dir + "/out/" + fs::path(p).stem().string() + ".png")) << p;
  const auto before = fs::last_write_time(dir + "/out/frame_1.png");
  ASSERT_EQ(run_script(bin, "warp_parallel.sh", list + " '" + dir + "/out/{stem}.png' -c " + c), 0);
  EXPECT_EQ(fs::last_write_time(dir + "/out/frame_1.png"), before);
  fs::remove_all(dir);
}

}  // namespace
