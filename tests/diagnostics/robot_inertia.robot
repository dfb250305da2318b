// Robot: inertia tensors must be symmetric positive definite (and physical).
robot Bad {
  joint q1 : revolute { range = [-pi, pi]; mass = 1 kg;
                        inertia = [[0.1, 0.02, 0], [0, 0.1, 0], [0, 0, 0.1]] kg*m^2; }
  joint q2 : revolute { range = [-pi, pi]; mass = 1 kg;
                        inertia = [[0.1, 0, 0], [0, -0.1, 0], [0, 0, 0.1]] kg*m^2; }
  joint q3 : revolute { range = [-pi, pi]; mass = 1 kg;
                        inertia = [0.01, 0.01, 0.5, 0, 0, 0] kg*m^2; }
}
