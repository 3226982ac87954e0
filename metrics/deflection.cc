#include "metrics/deflection.h"

#include <cmath>

namespace crane::metrics {

double FinalValue(const std::vector<double>& t, const std::vector<double>& z, double window) {
  if (t.empty()) return NAN;
  const double from = t.back() - window;
  double sum = 0.0;
  int n = 0;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= from - 1e-9) sum += z[i], ++n;
  return sum / n;
}

}  // namespace crane::metrics
