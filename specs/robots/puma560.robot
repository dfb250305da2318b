// Unimation PUMA 560 in modified DH, with the kinematic and inertial parameters of
//   B. Armstrong, O. Khatib, J. Burdick, "The Explicit Dynamic Model and Inertial Parameters of
//   the PUMA 560 Arm", IEEE ICRA 1986, pp. 510-518,
// as tabulated in P. Corke's Robotics Toolbox (puma560akb / mdl_puma560akb: p560m, modified DH,
// SI units). Toolbox columns map to orc's: alpha -> alpha, A -> d, D -> r, theta offset 0.
// Centres of mass `r` are in link frame i, inertias about the centre of mass (Ixx Iyy Izz, no
// products). Link 1 has m = 0 and Izz = 0.35 kg m^2 (AKB report only the inertia about axis 1).
// Its Ixx, Iyy never enter the joint dynamics of a fixed-base arm (link 1 only turns about z1 and
// has no products of inertia); orc's checker requires a positive definite tensor, so they are set
// to 0.175 each, the smallest physical choice (a flat disc: Ixx + Iyy >= Izz).
// Rotor inertia: reflected motor inertia Jm G^2 from the toolbox's Jm and gear ratios G:
//   291e-6*62.6111^2 = 1.14076, 409e-6*107.815^2 = 4.75425, 299e-6*53.7063^2 = 0.862426,
//   35e-6*76.0364^2 = 0.202354, 35e-6*71.923^2 = 0.181052, 35e-6*76.686^2 = 0.205826 kg m^2.
// Friction: AKB/puma560akb give none (0 here). Joint ranges: AKB give none; the ranges below are
// nominal (+-160, +-110, +-135, +-266, +-100, +-266 deg) and only bound the configurations drawn
// by tests. tau_max: none (inf). Tool: none (identity), the model ends at the flange frame 6.
robot PUMA560 {
  gravity = [0, 0, -9.81] m/s^2;
  joint q1 : revolute {
    alpha = 0; d = 0 m; theta = 0; r = 0 m;
    range = [-160, 160] deg;
    mass = 0 kg;  com = [0, 0, 0] m;
    inertia = [[0.175, 0, 0], [0, 0.175, 0], [0, 0, 0.35]] kg*m^2;
    rotor_inertia = 1.14076 kg*m^2;
  }
  joint q2 : revolute {
    alpha = -pi/2; d = 0 m; theta = 0; r = 0.2435 m;
    range = [-110, 110] deg;
    mass = 17.4 kg;  com = [0.068, 0.006, -0.016] m;
    inertia = [[0.13, 0, 0], [0, 0.524, 0], [0, 0, 0.539]] kg*m^2;
    rotor_inertia = 4.75425 kg*m^2;
  }
  joint q3 : revolute {
    alpha = 0; d = 0.4318 m; theta = 0; r = -0.0934 m;
    range = [-135, 135] deg;
    mass = 4.8 kg;  com = [0, -0.070, 0.014] m;
    inertia = [[0.066, 0, 0], [0, 0.0125, 0], [0, 0, 0.066]] kg*m^2;
    rotor_inertia = 0.862426 kg*m^2;
  }
  joint q4 : revolute {
    alpha = pi/2; d = -0.0203 m; theta = 0; r = 0.4331 m;
    range = [-266, 266] deg;
    mass = 0.82 kg;  com = [0, 0, -0.019] m;
    inertia = [[1.8e-3, 0, 0], [0, 1.8e-3, 0], [0, 0, 1.3e-3]] kg*m^2;
    rotor_inertia = 0.202354 kg*m^2;
  }
  joint q5 : revolute {
    alpha = -pi/2; d = 0 m; theta = 0; r = 0 m;
    range = [-100, 100] deg;
    mass = 0.34 kg;  com = [0, 0, 0] m;
    inertia = [[0.3e-3, 0, 0], [0, 0.3e-3, 0], [0, 0, 0.4e-3]] kg*m^2;
    rotor_inertia = 0.181052 kg*m^2;
  }
  joint q6 : revolute {
    alpha = pi/2; d = 0 m; theta = 0; r = 0 m;
    range = [-266, 266] deg;
    mass = 0.09 kg;  com = [0, 0, 0.032] m;
    inertia = [[0.15e-3, 0, 0], [0, 0.15e-3, 0], [0, 0, 0.04e-3]] kg*m^2;
    rotor_inertia = 0.205826 kg*m^2;
  }
}
