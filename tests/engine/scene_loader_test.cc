#include "engine/scene_loader.h"
#include <gtest/gtest.h>
TEST(Placeholder, Builds) {}
