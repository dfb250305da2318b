// Body of the user controller C of user_pd.rt (docs/simulation.md, "User modules"): joint PD
// plus gravity compensation toward a fixed configuration,
//   tau = Kp (q_ref - q) - Kd qd + g(q),   g(q) = N(q, 0) (the torque that holds the arm at q).
// orc declares before this body:
//   Robot::Vec in_q, in_qd;                      measured joint positions (rad), speeds (rad/s)
//   Robot::Vec out_tau;                          the command (N*m)
//   Eigen::Matrix<double, 6, 1> p_Kp, p_Kd, p_q_ref;   N*m/rad, N*m*s/rad, rad
Robot::Data data_{};
Robot::Vec gravity_{};

int compute(orc::Micros /*t_us*/) noexcept {
  Robot::nonlinear_effects(in_q, Robot::Vec::Zero(), data_, gravity_);
  out_tau = p_Kp.cwiseProduct(p_q_ref - in_q) - p_Kd.cwiseProduct(in_qd) + gravity_;
  return orc::kOk;
}
