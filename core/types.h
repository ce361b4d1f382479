// core/types.h: the numeric types every room of railquake shares.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <cstdint>
#include <numbers>
#include <vector>

namespace rq {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
using SparseMatrix = Eigen::SparseMatrix<double>;  // column major
using Triplet = Eigen::Triplet<double>;
using Triplets = std::vector<Triplet>;

inline constexpr double kPi = std::numbers::pi;

}  // namespace rq
