// Fixture for tests/unit/test_include_boundary.cpp: every include below is forbidden in
// models/. Never compiled.
#pragma once
#include <fstream>
#include <thread>
#include <chrono>
#include <dds/dds.h>
#include <linux/can.h>
#include <hdf5.h>
#include <spdlog/spdlog.h>
#include "some_other_room/header.hpp"
