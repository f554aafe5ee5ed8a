#include "amesh/common/status.h"

#include <gtest/gtest.h>

namespace amesh {
namespace {

Expected<int> half(int x) {
  if (x % 2) return invalid_argument("odd: " + std::to_string(x));
  return x / 2;
}

Expected<int> quarter(int x) {
  AMESH_ASSIGN_OR_RETURN(int h, half(x));
  AMESH_ASSIGN_OR_RETURN(int q, half(h));
  return q;
}

Status check_positive(int x) {
  if (x <= 0) return out_of_range("not positive");
  return {};
}

Status both(int a, int b) {
  AMESH_RETURN_IF_ERROR(check_positive(a));
  AMESH_RETURN_IF_ERROR(check_positive(b));
  return {};
}

TEST(Status, OkByDefault) {
  Status s;
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.to_string(), "OK");
}

TEST(Status, ToStringNamesCode) {
  EXPECT_EQ(invalid_argument("vertex 3").to_string(), "INVALID_ARGUMENT: vertex 3");
  EXPECT_EQ(parse_error("x").with_context("line 7").to_string(), "PARSE_ERROR: line 7: x");
}

TEST(Expected, PropagatesFirstError) {
  EXPECT_EQ(*quarter(12), 3);
  auto e = quarter(6);
  ASSERT_FALSE(e);
  EXPECT_EQ(e.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(e.status().message(), "odd: 3");
}

TEST(Expected, OkStatusBecomesInternal) {
  Expected<int> e{Status{}};
  ASSERT_FALSE(e);
  EXPECT_EQ(e.status().code(), StatusCode::kInternal);
}

TEST(Status, ReturnIfError) {
  EXPECT_TRUE(both(1, 2).ok());
  EXPECT_EQ(both(1, -2).code(), StatusCode::kOutOfRange);
}

}  // namespace
}  // namespace amesh
