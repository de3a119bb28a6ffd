#pragma once
// Checks shared by the library tests: an InvalidInput naming a word, and a recorder of
// the stage reports of a ProgressCallback.

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "framefield/core/error.h"

namespace framefield::test {

/// Expects `call()` to throw InvalidInput whose message contains `word`.
template <class Call>
void expect_invalid(Call&& call, const std::string& word) {
  try {
    call();
    ADD_FAILURE() << "no exception, expected one naming " << word;
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}

/// Every (stage, fraction) a ProgressCallback received: pass &StageRecorder::callback
/// and the recorder as its user pointer.
struct StageRecorder {
  std::vector<std::pair<std::string, double>> calls;
  static void callback(const char* stage, double fraction, void* user) {
    static_cast<StageRecorder*>(user)->calls.emplace_back(stage, fraction);
  }
};

}  // namespace framefield::test
