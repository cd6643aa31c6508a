// A bank model with one run's state, for tests that call the soil-wheel functions directly.
#pragma once

#include "model/bank.hpp"

namespace egress::test {

struct BankFixture {
  BankFixture(const Bank& bank, double dx) : model(bank, dx), state(model) {}
  BankModel model;
  BankState state;
};

}  // namespace egress::test
