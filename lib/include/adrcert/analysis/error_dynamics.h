#pragma once
/// @file error_dynamics.h
/// The linear error dynamics ζ' = A ζ of docs/theory.md §2 and their scaled form A_s of §4, with
/// the block matrices Hc, Ho, W1, W2, C0, C1, C2 of the paper.
/// State order: ζ = [e1; e2; z̃1; z̃2; z̃3; ũ] (each block n), ζ̄ = S ζ.
/// These assume w_c = ẑ3 and B0 = B; the general loop is in interconnection.h.

#include <Eigen/Core>

#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"

namespace adrcert {

/// Hc = [0 I; −Kp −Kd] (eq:general:Hc_def). kp, kd: per-axis diagonals.
Eigen::MatrixXd Hc(const Eigen::VectorXd& kp, const Eigen::VectorXd& kd);
/// Ho = [−K1 I 0; −K2 0 I; −K3 0 0] (eq:general:Ho_def).
Eigen::MatrixXd Ho(const Eigen::VectorXd& k1, const Eigen::VectorXd& k2, const Eigen::VectorXd& k3);
/// Kc = [Kp Kd] ∈ R^{n×2n}.
Eigen::MatrixXd Kc(const Eigen::VectorXd& kp, const Eigen::VectorXd& kd);
/// W1 = [0 0 0; −Kp −Kd −I] ∈ R^{2n×3n} (eq:general:Hc_def).
Eigen::MatrixXd W1(const Eigen::VectorXd& kp, const Eigen::VectorXd& kd);
/// W2 = [Kp Kd I] ∈ R^{n×3n} (eq:general:stability:control law derivative).
Eigen::MatrixXd W2(const Eigen::VectorXd& kp, const Eigen::VectorXd& kd);
/// C0 = [0; −I; 0], C1 = [0; 0; I] ∈ R^{3n×n}; C2 = [0; I] ∈ R^{2n×n}.
Eigen::MatrixXd C0(int n);
Eigen::MatrixXd C1(int n);
Eigen::MatrixXd C2(int n);

/// The unscaled error-dynamics matrix of docs/theory.md §2:
///   A = [Hc, W1, C2 B; 0, Ho, C0 B; B⁻¹Kc Hc, B⁻¹(Kc W1 + W2 Ho), −T⁻¹]
/// (eq:general:regulator error dynamics), (eq:general:observator error dynamics).
/// @throws std::invalid_argument on size mismatch between plant and gains.
Eigen::MatrixXd ErrorDynamicsMatrix(const Plant& plant, const PhysicalGains& gains);

/// The scaled error-dynamics matrix A_s built from the scaled block formulas of docs/theory.md §4
/// (eq:general:regulator auxiliary error dynamics),
/// (eq:general:observator auxiliary error dynamics), (eq:general:stability:control law
/// derivative). Equal to S A S⁻¹ (tested, not used to build it).
Eigen::MatrixXd ScaledErrorDynamicsMatrix(const Plant& plant, const ScaledGains& gains);

}  // namespace adrcert
