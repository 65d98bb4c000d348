#include "engine/scene_loader.h"
#include <gtest/gtest.h>
TEST(Placeholder2, Builds) {}
