// libFuzzer target: an estimator weights file's text into
// controller::DeflectionEstimator::FromJson (what Load reads). Bad input must
// throw crane::InputError; anything else escaping is a finding. Weights that
// load are finite, and ToJson writes them back to a file that loads to the
// same JSON.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "controller/estimator/estimator.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crane::controller;
  const std::string text(reinterpret_cast<const char*>(data), size);
  DeflectionEstimator e;
  try {
    e = DeflectionEstimator::FromJson(text, "fuzz.json");
  } catch (const crane::InputError&) {
    return 0;
  }
  for (const Network& n : e.members()) {
    if (!n.w_h.allFinite() || !n.b_h.allFinite() || !n.w_y.allFinite() || !n.b_y.allFinite() || !n.x_min.allFinite() ||
        !n.x_max.allFinite() || !n.y_min.allFinite() || !n.y_max.allFinite()) {
      __builtin_trap();
    }
  }
  const std::string json = e.ToJson();
  if (DeflectionEstimator::FromJson(json, "again.json").ToJson() != json) __builtin_trap();
  return 0;
}
