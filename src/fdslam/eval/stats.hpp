#pragma once
#include <cstddef>
#include <vector>

namespace fdslam::eval {

/// Summary of a set of errors, defined as numpy computes them in TUM's scripts:
/// rmse = sqrt(mean(e^2)), std is the population standard deviation, median averages the two middle
/// values of an even count.
struct ErrorStats {
  std::size_t count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
};

/// Statistics of `values`; all zero when it is empty.
ErrorStats compute_stats(std::vector<double> values);
/// The median as numpy.median defines it (empty -> 0).
double median(std::vector<double> values);
/// The arithmetic mean, summed in order (empty -> 0).
double mean(std::vector<double> values);

}  // namespace fdslam::eval
