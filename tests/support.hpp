#pragma once
// Everything in tests/support/ at once.

#include "support/random.hpp"
