// Robot: unknown robot and joint properties, an unknown joint type, a duplicate joint,
// a duplicate property, a tool that is not a frame.
robot Bad {
  payload = 3 kg;
  tool = [[1, 0, 0, 0], [0, 1, 0, 0]];
  joint q1 : revolute { range = [-pi, pi]; stiffness = 100; range = [-1, 1]; }
  joint q2 : spherical { range = [-pi, pi]; }
  joint q1 : revolute { range = [-pi, pi]; }
}

robot Empty { gravity = [0, 0, -9.81] m/s^2; }
