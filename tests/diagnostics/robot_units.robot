// Robot: lengths in radians, an angle in metres, a mass in seconds, a prismatic range in radians,
// an inertia in kg (the units of a revolute and of a prismatic joint differ).
robot Bad {
  joint q1 : revolute { alpha = 0.1 m; d = 90 deg; range = [-pi, pi] rad; mass = 2 s; }
  joint q2 : prismatic { range = [0, 1] rad; inertia = [[1, 0, 0], [0, 1, 0], [0, 0, 1]] kg; }
  joint q3 : prismatic { range = [0, 1] m; viscous = 2 N*m*s/rad; }
}
