// SimTK::Function view of a ScalarFunction of zero or one argument: for
// MobilizedBody::FunctionBased (a coordinate) and Constraint::PrescribedMotion
// (time), both of which own and delete it.
#pragma once

#include <memory>

#include "math/scalar_function.h"
#include "model/simbody.h"

namespace sinew {

class FunctionAdapter final : public SimTK::Function {
public:
    FunctionAdapter(std::shared_ptr<const ScalarFunction> f, int numArguments)
        : f_(std::move(f)), n_(numArguments) {}
    SimTK::Real calcValue(const SimTK::Vector& x) const override { return f_->value(n_ ? x[0] : 0.0); }
    SimTK::Real calcDerivative(const SimTK::Array_<int>& components, const SimTK::Vector& x) const override {
        if (n_ == 0) return 0.0;
        return f_->derivative(x[0], static_cast<int>(components.size()));
    }
    int getArgumentSize() const override { return n_; }
    int getMaxDerivativeOrder() const override { return 3; }

private:
    std::shared_ptr<const ScalarFunction> f_;
    int n_;
};

}  // namespace sinew
