// A small valid 3-joint robot (RRP) for the diagnostics cases.
robot R3 {
  joint a : revolute { range = [-pi, pi]; mass = 1 kg; }
  joint b : revolute { alpha = -pi/2; range = [-2pi/3, 2pi/3]; mass = 1 kg; }
  joint c : prismatic { d = 0.3 m; range = [0, 200] mm; mass = 0.5 kg; }
}
