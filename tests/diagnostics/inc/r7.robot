// A valid 7-joint robot: its jointvec has 7 entries (rotor inertias: M(q) invertible).
robot R7 {
  joint q1 : revolute { range = [-pi, pi]; rotor_inertia = 0.01 kg*m^2; }
  joint q2 : revolute { alpha = -pi/2; range = [-pi, pi]; rotor_inertia = 0.01 kg*m^2; }
  joint q3 : revolute { alpha = pi/2; r = 0.3 m; range = [-pi, pi]; rotor_inertia = 0.01 kg*m^2; }
  joint q4 : revolute { alpha = pi/2; range = [-pi, pi]; rotor_inertia = 0.01 kg*m^2; }
  joint q5 : revolute { alpha = -pi/2; r = 0.3 m; range = [-pi, pi]; rotor_inertia = 0.01 kg*m^2; }
  joint q6 : revolute { alpha = pi/2; range = [-pi, pi]; rotor_inertia = 0.01 kg*m^2; }
  joint q7 : revolute { alpha = -pi/2; r = 0.1 m; range = [-pi, pi]; rotor_inertia = 0.01 kg*m^2; }
}
