// AID-V5 6R arm of RR-2654 (Table 1), in the reading orc adopts (docs/models.md, "AID-V5").
//
// Kinematics. Table 1 read literally (modified DH, theta_i = q_i) does not reproduce the initial
// poses Rd_init of section 5 (see specs/robots/aid_v5_table1.robot and tests/test_model_paper.py).
// This file differs from Table 1 in four entries, which put O6 on every Rd_init of section 5 to
// the rounding of the printed numbers:
//   alpha2 = -pi/2 (Table 1: +pi/2), alpha4 = +pi/2 (Table 1: -pi/2),
//   theta2 = q2 - pi/2, theta3 = q3 + pi/2 (Table 1: q2, q3).
// Equivalently: Table 1 with joints 2 and 3 turning the other way and offset by -/+ pi/2.
// Under it the elbow singularity is sin q3 = 0 (q3 = 0 as eq. 35 and section 5.3 say) and
// det J = -d3 r4 (r4 sin(q2 + q3) + d3 sin q2) sin q3 sin q5.
//
// Inertial parameters. The paper gives none. The set below is a plausible 1 m-class 6R arm built
// from simple homogeneous solids (aluminium-housing masses, motors lumped into the links); it is
// a documented choice, not data of the real AID-V5. Inertias are about the centre of mass in the
// axes of link frame i:
//   solid cylinder, mass m, radius R, length L:  I_axis = m R^2 / 2,
//                                                 I_perp = m (3 R^2 + L^2) / 12;
//   solid sphere, radius R:                        I = 2 m R^2 / 5.
// Link 1: shoulder column below O1 along -z1: m 8 kg, R 0.08, L 0.20, com z = -0.10;
//         I_axis(z) = 8*0.0064/2 = 0.0256, I_perp = 8*(0.0192+0.04)/12 = 0.039467.
// Link 2: upper arm from O2 to O3 along +x2 (d3 = 0.26): m 6 kg, R 0.05, L 0.26, com x = 0.13;
//         I_axis(x) = 6*0.0025/2 = 0.0075, I_perp = 6*(0.0075+0.0676)/12 = 0.03755.
// Link 3: forearm from O3 to O4, which lies at -r4 y3 (alpha4 = +pi/2, r4 = 0.40): m 4 kg,
//         R 0.04, L 0.40, com y = -0.20; I_axis(y) = 4*0.0016/2 = 0.0032,
//         I_perp = 4*(0.0048+0.16)/12 = 0.054933.
// Link 4: wrist-roll housing behind O4 along -z4: m 1.5 kg, R 0.04, L 0.08, com z = -0.04;
//         I_axis(z) = 1.5*0.0016/2 = 0.0012, I_perp = 1.5*(0.0048+0.0064)/12 = 0.0014.
// Link 5: wrist-pitch body, sphere at the wrist centre O4 = O5: m 1 kg, R 0.05;
//         I = 0.4*1*0.0025 = 0.001.
// Link 6: flange from the wrist centre to O6 (r6 = 0.13 along z6), i.e. along -z6 in frame 6:
//         m 0.5 kg, R 0.03, L 0.13, com z = -0.065; I_axis(z) = 0.5*0.0009/2 = 0.000225,
//         I_perp = 0.5*(0.0027+0.0169)/12 = 0.00081667.
// Drives (also a choice): rotor inertia = reflected motor inertia J_m G^2 (e.g. 2e-5 kg m^2 at
// G = 100 -> 0.2 kg m^2), viscous and Coulomb friction at the joint, torque limits sized to
// about three times the worst static gravity torque (joint 2 stretched out: about 45 N m).
robot AID_V5 {
  gravity = [0, 0, -9.81] m/s^2;
  joint q1 : revolute {
    alpha = 0; d = 0 m; theta = 0; r = 0 m;
    range = [-3pi/4, 3pi/4];
    mass = 8 kg;  com = [0, 0, -0.10] m;
    inertia = [[0.039467, 0, 0], [0, 0.039467, 0], [0, 0, 0.0256]] kg*m^2;
    viscous = 2.0 N*m*s/rad;  coulomb = 1.0 N*m;  rotor_inertia = 0.2 kg*m^2;  tau_max = 150 N*m;
  }
  joint q2 : revolute {
    alpha = -pi/2; d = 0 m; theta = -pi/2; r = 0 m;
    range = [-3pi/4, 3pi/4];
    mass = 6 kg;  com = [0.13, 0, 0] m;
    inertia = [[0.0075, 0, 0], [0, 0.03755, 0], [0, 0, 0.03755]] kg*m^2;
    viscous = 2.0 N*m*s/rad;  coulomb = 1.0 N*m;  rotor_inertia = 0.2 kg*m^2;  tau_max = 150 N*m;
  }
  joint q3 : revolute {
    alpha = 0; d = 0.26 m; theta = pi/2; r = 0 m;
    range = [-3pi/4, 3pi/4];
    mass = 4 kg;  com = [0, -0.20, 0] m;
    inertia = [[0.054933, 0, 0], [0, 0.0032, 0], [0, 0, 0.054933]] kg*m^2;
    viscous = 1.5 N*m*s/rad;  coulomb = 0.8 N*m;  rotor_inertia = 0.1 kg*m^2;  tau_max = 80 N*m;
  }
  joint q4 : revolute {
    alpha = pi/2; d = 0 m; theta = 0; r = 0.40 m;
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
