// Fixture for tests/unit/test_include_boundary.cpp: every include below is allowed in
// models/. Never compiled.
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <span>
#include "ringguard/models/kinematics.hpp"
