// A valid 7-joint robot: its jointvec has 7 entries.
robot R7 {
  joint q1 : revolute { range = [-pi, pi]; }
  joint q2 : revolute { alpha = -pi/2; range = [-pi, pi]; }
  joint q3 : revolute { alpha = pi/2; r = 0.3 m; range = [-pi, pi]; }
  joint q4 : revolute { alpha = pi/2; range = [-pi, pi]; }
  joint q5 : revolute { alpha = -pi/2; r = 0.3 m; range = [-pi, pi]; }
  joint q6 : revolute { alpha = pi/2; range = [-pi, pi]; }
  joint q7 : revolute { alpha = -pi/2; r = 0.1 m; range = [-pi, pi]; }
}
