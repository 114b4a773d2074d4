#pragma once
// Fixed-capacity Eigen matrices for the numeric hot loops (Newton
// corrections, tangents): storage on the stack, no heap allocation per
// step. The capacity covers every system csgen builds: the scene reader
// caps chains at 30 links, 2 (30 + 1) = 62 unknowns (docs/reliability.md).
// Eigen runs the same algorithms on them as on MatrixXd (their sizes are
// still dynamic), so results are the same to the bit.
// Include only in motion/src translation units that already use Eigen.

#include <Eigen/Dense>

#include <cstddef>
#include <stdexcept>
#include <string>

namespace csgen {

constexpr int kMaxUnknowns = 64;
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxUnknowns, kMaxUnknowns>;
using SmallRowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxUnknowns, kMaxUnknowns>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxUnknowns, 1>;

// Sizes first (an internal error beyond the capacity: the scene caps keep
// every system inside it).
inline void require_small(std::size_t n, const char* where) {
  if (n > std::size_t(kMaxUnknowns)) {
    throw std::length_error(std::string(where) + ": " + std::to_string(n) + " unknowns, more than the " +
                            std::to_string(kMaxUnknowns) + " the numeric kernels hold");
  }
}

}  // namespace csgen
