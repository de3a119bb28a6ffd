#include "framefield/core/file_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "framefield/core/error.h"

using namespace framefield;
namespace fs = std::filesystem;

namespace {

// A fresh empty folder for one test, removed afterwards.
class FileIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ff_file_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string at(const std::string& name) const { return (dir_ / name).string(); }
  // Names in the folder (hidden temporary files included).
  std::set<std::string> listing() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
    return names;
  }
  static std::string content(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  fs::path dir_;
};

template <class Fn>
std::string io_error_of(Fn&& fn) {
  try {
    fn();
  } catch (const IoError& e) {
    return e.what();
  }
  return "(no IoError)";
}

}  // namespace

TEST_F(FileIo, ReadFileReturnsEveryByte) {
  std::string bytes;
  for (int i = 0; i < 200000; ++i) bytes.push_back(static_cast<char>(i * 7 % 256));  // > 64 KiB
  bytes[5] = '\0';
  std::ofstream(at("b.bin"), std::ios::binary) << bytes;
  EXPECT_EQ(read_file(at("b.bin"), "the data"), bytes);
  std::ofstream(at("empty.txt")).close();
  EXPECT_EQ(read_file(at("empty.txt"), "the data"), "");
}

TEST_F(FileIo, ReadFileReadsFilesThatDoNotKnowTheirSize) {
  // /proc files report size 0 but have content.
  const std::string status = read_file("/proc/self/status", "the status");
  EXPECT_NE(status.find("Pid:"), std::string::npos);
}

TEST_F(FileIo, ReadFileNamesTheFileItCannotRead) {
  const std::string missing = io_error_of([&] { read_file(at("missing.off"), "the mesh"); });
  EXPECT_NE(missing.find(at("missing.off") + ": cannot open the mesh"), std::string::npos)
      << missing;
  const std::string folder = io_error_of([&] { read_file(dir_.string(), "the mesh"); });
  EXPECT_NE(folder.find(dir_.string() + ": cannot"), std::string::npos) << folder;
}

TEST_F(FileIo, TemporarySiblingStaysInTheFolderAndKeepsTheExtension) {
  const std::string a = temporary_sibling(at("pic.png")), b = temporary_sibling(at("pic.png"));
  EXPECT_NE(a, b);
  EXPECT_EQ(fs::path(a).parent_path(), dir_);
  EXPECT_EQ(fs::path(a).extension(), ".png");
  EXPECT_EQ(fs::path(a).filename().string().rfind(".pic.tmp-", 0), 0u) << a;
  EXPECT_EQ(temporary_sibling("plain").rfind(".plain.tmp-", 0), 0u);
}

TEST_F(FileIo, WriteFileAtomicallyReplacesTheFileAndLeavesNoTemporary) {
  write_file_atomically(at("out.txt"), "first");
  write_file_atomically(at("out.txt"), std::string("sec\0nd", 6));
  EXPECT_EQ(content(at("out.txt")), std::string("sec\0nd", 6));
  EXPECT_EQ(listing(), (std::set<std::string>{"out.txt"}));
}

TEST_F(FileIo, WriteFileAtomicallyIntoAMissingFolderNamesTheFile) {
  const std::string path = at("nowhere/out.txt");
  const std::string e = io_error_of([&] { write_file_atomically(path, "x"); });
  EXPECT_NE(e.find(path + ": cannot open for writing"), std::string::npos) << e;
  EXPECT_TRUE(listing().empty());
}

TEST_F(FileIo, AFailedRenameRemovesTheTemporaryAndKeepsTheTarget) {
  // A non-empty folder cannot be replaced by a file.
  fs::create_directories(at("taken/inside"));
  const std::string e = io_error_of([&] { write_file_atomically(at("taken"), "x"); });
  EXPECT_NE(e.find(at("taken") + ": cannot move the temporary file into place"), std::string::npos)
      << e;
  EXPECT_EQ(listing(), (std::set<std::string>{"taken"}));
  EXPECT_TRUE(fs::is_directory(at("taken/inside")));
}

TEST_F(FileIo, StagedFileCommitsOnlyWhenAsked) {
  std::ofstream(at("keep.txt")) << "old";
  {
    StagedFile staged(at("keep.txt"));
    EXPECT_EQ(staged.target(), at("keep.txt"));
    EXPECT_EQ(fs::path(staged.path()).parent_path(), dir_);
    std::ofstream(staged.path()) << "new but abandoned";
    EXPECT_EQ(listing().size(), 2u);
  }  // an error path: no commit
  EXPECT_EQ(content(at("keep.txt")), "old");
  EXPECT_EQ(listing(), (std::set<std::string>{"keep.txt"}));
  {
    StagedFile staged(at("keep.txt"));
    std::ofstream(staged.path()) << "new";
    staged.commit();
    staged.commit();  // a second commit does nothing
  }
  EXPECT_EQ(content(at("keep.txt")), "new");
  EXPECT_EQ(listing(), (std::set<std::string>{"keep.txt"}));
}

TEST_F(FileIo, CommittingNothingIsAnErrorNamingTheTarget) {
  std::ofstream(at("keep.txt")) << "old";
  StagedFile staged(at("keep.txt"));
  const std::string e = io_error_of([&] { staged.commit(); });
  EXPECT_NE(e.find(at("keep.txt") + ":"), std::string::npos) << e;
  EXPECT_EQ(content(at("keep.txt")), "old");
}
