// Checking that bad input is refused with a message that names what is wrong.
#pragma once
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.h"

namespace apprentice::test {

/// Expects f() to throw apprentice::Error with `fragment` (an option, a file, a value) in its
/// message.
template <class F>
void expectErrorNaming(F&& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no error naming " << fragment;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

/// Expects f() to throw apprentice::Error whose message holds every one of `fragments`.
template <class F>
void expectErrorIn(F&& f, const std::vector<std::string>& fragments) {
  try {
    f();
    ADD_FAILURE() << "no Error thrown";
  } catch (const Error& e) {
    for (const auto& n : fragments) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
  }
}

}  // namespace apprentice::test
