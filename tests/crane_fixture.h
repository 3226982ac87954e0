// The shipped crane loaded for a test: model, data and the CraneModel binding.
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "controller/kinematics/paper_paths.h"
#include "sim/model.h"

namespace crane::sim::testing {

inline constexpr kinematics::CylinderPositions kLabStart = controller::kLabPathStart;
inline constexpr kinematics::CylinderPositions kLabEnd = controller::kLabPathEnd;

class CraneFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = LoadModel(DefaultModelPath());
    data_ = MakeData(model_.get());
    crane_ = std::make_unique<CraneModel>(model_.get());
  }
  mjModel* m() { return model_.get(); }
  mjData* d() { return data_.get(); }
  ModelPtr model_;
  DataPtr data_;
  std::unique_ptr<CraneModel> crane_;
};

}  // namespace crane::sim::testing
