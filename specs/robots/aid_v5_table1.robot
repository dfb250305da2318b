// AID-V5 of RR-2654 with Table 1 read literally: modified DH, theta_i = q_i, alpha as printed.
//
// Kept to test the paper against itself: this reading reproduces the printed J_O4 of section
// 5.1.1 (up to the factor d3 r4 missing from the printed determinant) but misses the Rd_init of
// section 5 by 0.37 m to over 1 m (tests/test_model_paper.py, docs/models.md). orc's simulations
// use specs/robots/aid_v5.robot. Inertial parameters: the numbers of aid_v5.robot, unchanged, so
// this file is only meaningful kinematically (with alpha4 = -pi/2 the forearm lies along +y3
// while the link-3 centre of mass stays at -0.20 y3).
robot AID_V5_TABLE1 {
  gravity = [0, 0, -9.81] m/s^2;
  joint q1 : revolute {
    alpha = 0; d = 0 m; theta = 0; r = 0 m;
    range = [-3pi/4, 3pi/4];
    mass = 8 kg;  com = [0, 0, -0.10] m;
    inertia = [[0.039467, 0, 0], [0, 0.039467, 0], [0, 0, 0.0256]] kg*m^2;
    viscous = 2.0 N*m*s/rad;  coulomb = 1.0 N*m;  rotor_inertia = 0.2 kg*m^2;  tau_max = 150 N*m;
  }
  joint q2 : revolute {
    alpha = pi/2; d = 0 m; theta = 0; r = 0 m;
    range = [-3pi/4, 3pi/4];
    mass = 6 kg;  com = [0.13, 0, 0] m;
    inertia = [[0.0075, 0, 0], [0, 0.03755, 0], [0, 0, 0.03755]] kg*m^2;
    viscous = 2.0 N*m*s/rad;  coulomb = 1.0 N*m;  rotor_inertia = 0.2 kg*m^2;  tau_max = 150 N*m;
  }
  joint q3 : revolute {
    alpha = 0; d = 0.26 m; theta = 0; r = 0 m;
    range = [-3pi/4, 3pi/4];
    mass = 4 kg;  com = [0, -0.20, 0] m;
    inertia = [[0.054933, 0, 0], [0, 0.0032, 0], [0, 0, 0.054933]] kg*m^2;
    viscous = 1.5 N*m*s/rad;  coulomb = 0.8 N*m;  rotor_inertia = 0.1 kg*m^2;  tau_max = 80 N*m;
  }
  joint q4 : revolute {
    alpha = -pi/2; d = 0 m; theta = 0; r = 0.40 m;
    range = [-pi, pi];
    mass = 1.5 kg;  com = [0, 0, -0.04] m;
    inertia = [[0.0014, 0, 0], [0, 0.0014, 0], [0, 0, 0.0012]] kg*m^2;
    viscous = 0.3 N*m*s/rad;  coulomb = 0.2 N*m;  rotor_inertia = 0.02 kg*m^2;  tau_max = 20 N*m;
  }
  joint q5 : revolute {
    alpha = pi/2; d = 0 m; theta = 0; r = 0 m;
    range = [-2pi/3, 2pi/3];
    mass = 1 kg;  com = [0, 0, 0] m;
    inertia = [[0.001, 0, 0], [0, 0.001, 0], [0, 0, 0.001]] kg*m^2;
    viscous = 0.3 N*m*s/rad;  coulomb = 0.2 N*m;  rotor_inertia = 0.02 kg*m^2;  tau_max = 20 N*m;
  }
  joint q6 : revolute {
    alpha = -pi/2; d = 0 m; theta = 0; r = 0.13 m;
    range = [-pi, pi];
    mass = 0.5 kg;  com = [0, 0, -0.065] m;
    inertia = [[0.00081667, 0, 0], [0, 0.00081667, 0], [0, 0, 0.000225]] kg*m^2;
    viscous = 0.2 N*m*s/rad;  coulomb = 0.1 N*m;  rotor_inertia = 0.01 kg*m^2;  tau_max = 10 N*m;
  }
}
