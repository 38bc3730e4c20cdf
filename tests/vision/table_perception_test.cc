#include <gtest/gtest.h>
TEST(TablePerception, Placeholder) {}
