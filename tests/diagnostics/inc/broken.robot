// A robot file with a syntax error: a property without its value.
robot Broken {
  joint a : revolute { range = ; }
}
