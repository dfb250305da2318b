// SCARA_RRPR: a 4-axis SCARA (revolute, revolute, prismatic, revolute) to exercise prismatic
// joints (sigma = 1), alpha = pi (z3 pointing down), a base that is not the world frame and a tool.
// Not a catalogue robot: geometry of a 0.65 m-reach class SCARA, inertias from simple solids
// (homogeneous, about the centre of mass, link-frame axes):
//   bar / cylinder of mass m, radius R, length L along its axis: I_axis = m R^2 / 2,
//   I_perp = m (3 R^2 + L^2) / 12.
// Base: frame 0 is 0.40 m above the world origin, turned by 30 deg about z (R = RotZ(pi/6)).
// Link 1: inner arm O1 -> O2, 0.35 m along +x1: m 5 kg, R 0.04, com x = 0.175;
//         I_axis(x) = 5*0.0016/2 = 0.004, I_perp = 5*(0.0048+0.1225)/12 = 0.0530417.
// Link 2: outer arm O2 -> O3, 0.30 m along +x2: m 3 kg, R 0.035, com x = 0.15;
//         I_axis(x) = 3*0.001225/2 = 0.0018375, I_perp = 3*(0.003675+0.09)/12 = 0.0234188.
// Link 3: quill (ball screw spline), moves along z3 = -z2 (alpha3 = pi), r = q3 + 0.05 m;
//         m 1 kg, R 0.01, L 0.30, com z = -0.15 (the quill sticks up behind frame 3);
//         I_axis(z) = 1*0.0001/2 = 0.00005, I_perp = 1*(0.0003+0.09)/12 = 0.0075250.
// Link 4: tool flange, disc R 0.04, L 0.02: m 0.4 kg, com z = 0.01;
//         I_axis(z) = 0.4*0.0016/2 = 0.00032, I_perp = 0.4*(0.0048+0.0004)/12 = 0.00017333.
// Tool: 0.08 m along z4 (a gripper's fingertip centre).
robot SCARA_RRPR {
  gravity = [0, 0, -9.81] m/s^2;
  base = [[0.8660254037844387, -0.5, 0, 0], [0.5, 0.8660254037844387, 0, 0], [0, 0, 1, 0.40]];
  tool = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.08]];
  joint q1 : revolute {
    alpha = 0; d = 0 m; theta = 0; r = 0 m;
    range = [-2.5, 2.5];
    mass = 5 kg;  com = [0.175, 0, 0] m;
    inertia = [[0.004, 0, 0], [0, 0.0530417, 0], [0, 0, 0.0530417]] kg*m^2;
    viscous = 1.0 N*m*s/rad;  coulomb = 0.5 N*m;  rotor_inertia = 0.05 kg*m^2;  tau_max = 60 N*m;
  }
  joint q2 : revolute {
    alpha = 0; d = 0.35 m; theta = 0; r = 0 m;
    range = [-2.5, 2.5];
    mass = 3 kg;  com = [0.15, 0, 0] m;
    inertia = [[0.0018375, 0, 0], [0, 0.0234188, 0], [0, 0, 0.0234188]] kg*m^2;
    viscous = 0.8 N*m*s/rad;  coulomb = 0.4 N*m;  rotor_inertia = 0.03 kg*m^2;  tau_max = 30 N*m;
  }
  joint q3 : prismatic {
    alpha = pi; d = 0.30 m; theta = 0; r = 0.05 m;
    range = [0, 200] mm;
    mass = 1 kg;  com = [0, 0, -0.15] m;
    inertia = [[0.007525, 0, 0], [0, 0.007525, 0], [0, 0, 0.00005]] kg*m^2;
    viscous = 20 N*s/m;  coulomb = 5 N;  rotor_inertia = 0.5 kg;  tau_max = 200 N;
  }
  joint q4 : revolute {
    alpha = 0; d = 0 m; theta = 0; r = 0 m;
    range = [-pi, pi];
    mass = 0.4 kg;  com = [0, 0, 0.01] m;
    inertia = [[0.00017333, 0, 0], [0, 0.00017333, 0], [0, 0, 0.00032]] kg*m^2;
    viscous = 0.1 N*m*s/rad;  coulomb = 0.05 N*m;  rotor_inertia = 0.005 kg*m^2;  tau_max = 5 N*m;
  }
}
