#include "math/scalar_function.h"

#include <algorithm>

#include "math/natural_spline.h"
#include "math/simm_spline.h"

namespace sinew {
namespace {

class Constant final : public ScalarFunction {
public:
    explicit Constant(double v) : v_(v) {}
    double value(double) const override { return v_; }
    double derivative(double, int) const override { return 0.0; }
    bool isConstant() const override { return true; }

private:
    double v_;
};

class Linear final : public ScalarFunction {
public:
    Linear(double a, double b) : a_(a), b_(b) {}
    double value(double x) const override { return a_ * x + b_; }
    double derivative(double, int order) const override { return order == 1 ? a_ : 0.0; }
    bool isConstant() const override { return a_ == 0.0; }
    bool refit(const FunctionSpec& s) override {
        if (s.kind != FunctionKind::Linear) return false;
        a_ = s.slope, b_ = s.intercept;
        return true;
    }

private:
    double a_, b_;
};

class Spline final : public ScalarFunction {
public:
    Spline(std::vector<double> x, std::vector<double> y) : s_(std::move(x), std::move(y)) {}
    double value(double x) const override { return s_.value(x); }
    double derivative(double x, int order) const override {
        switch (order) {
            case 1: return s_.firstDerivative(x);
            case 2: return s_.secondDerivative(x);
            case 3: return s_.thirdDerivative(x);
            default: return 0.0;
        }
    }
    bool refit(const FunctionSpec& s) override {
        if (s.kind != FunctionKind::Spline || s.x.size() != s_.x().size()) return false;
        s_ = SimmSpline(s.x, s.y);
        return true;
    }

private:
    SimmSpline s_;
};

class Multiplier final : public ScalarFunction {
public:
    Multiplier(double k, std::unique_ptr<ScalarFunction> f) : k_(k), f_(std::move(f)) {}
    double value(double x) const override { return k_ * f_->value(x); }
    double derivative(double x, int order) const override { return k_ * f_->derivative(x, order); }
    bool isConstant() const override { return k_ == 0.0 || f_->isConstant(); }
    bool refit(const FunctionSpec& s) override {
        if (s.kind != FunctionKind::Multiplier || s.inner.size() != 1 || !f_->refit(s.inner.front())) return false;
        k_ = s.scale;
        return true;
    }

private:
    double k_;
    std::unique_ptr<ScalarFunction> f_;
};

// OpenSim's PiecewiseLinearFunction: straight lines between the knots, and the
// first (last) piece's line continued outside them. Derivatives of order >= 2 are
// 0, as OpenSim's calcDerivative reports.
class PiecewiseLinear final : public ScalarFunction {
public:
    PiecewiseLinear(std::vector<double> x, std::vector<double> y) : x_(std::move(x)), y_(std::move(y)) {
        for (size_t i = 0; i + 1 < x_.size(); ++i) slope_.push_back((y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]));
    }
    bool refit(const FunctionSpec& s) override {
        if (s.kind != FunctionKind::PiecewiseLinear || s.x.size() != x_.size()) return false;
        *this = PiecewiseLinear(s.x, s.y);
        return true;
    }
    double value(double x) const override {
        const size_t i = piece(x);
        return y_[i] + (x - x_[i]) * slope_[i];
    }
    double derivative(double x, int order) const override { return order == 1 ? slope_[piece(x)] : 0.0; }
    bool isConstant() const override {
        return std::all_of(slope_.begin(), slope_.end(), [](double b) { return b == 0.0; });
    }

private:
    // The piece whose line gives f(x): the last one starting at or before x,
    // the first one before x0.
    size_t piece(double x) const {
        const size_t k = static_cast<size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin());
        return std::min(k == 0 ? 0 : k - 1, slope_.size() - 1);
    }
    std::vector<double> x_, y_, slope_;
};

// OpenSim's PolynomialFunction (SimTK::Function::Polynomial): coefficients
// highest power first, evaluated by Horner's rule.
class Polynomial final : public ScalarFunction {
public:
    explicit Polynomial(std::vector<double> c) : c_(std::move(c)) {}
    bool refit(const FunctionSpec& s) override {
        if (s.kind != FunctionKind::Polynomial || s.coefficients.size() != c_.size()) return false;
        c_ = s.coefficients;
        return true;
    }
    double value(double x) const override { return horner(c_, x); }
    double derivative(double x, int order) const override {
        std::vector<double> d = c_;
        for (int k = 0; k < order && !d.empty(); ++k) {
            const size_t n = d.size() - 1;  // degree
            for (size_t i = 0; i < n; ++i) d[i] *= static_cast<double>(n - i);
            d.pop_back();
        }
        return horner(d, x);
    }
    bool isConstant() const override {
        return c_.size() <= 1 || std::all_of(c_.begin(), c_.end() - 1, [](double v) { return v == 0.0; });
    }

private:
    static double horner(const std::vector<double>& c, double x) {
        double v = 0.0;
        for (double ci : c) v = v * x + ci;
        return v;
    }
    std::vector<double> c_;
};

class Natural final : public ScalarFunction {
public:
    Natural(int degree, std::vector<double> x, std::vector<double> y)
        : degree_(degree), size_(x.size()), s_(degree, std::move(x), std::move(y)) {}
    double value(double x) const override { return s_.value(x); }
    double derivative(double x, int order) const override { return s_.derivative(x, order); }
    bool refit(const FunctionSpec& s) override {
        if (s.kind != FunctionKind::NaturalSpline || s.degree != degree_ || s.x.size() != size_) return false;
        s_ = NaturalSpline(s.degree, s.x, s.y);
        return true;
    }

private:
    int degree_;
    size_t size_;
    NaturalSpline s_;
};

// Chain rule (Faa di Bruno up to third order) for f(g(x)).
class Composed final : public ScalarFunction {
public:
    Composed(std::shared_ptr<const ScalarFunction> f, std::shared_ptr<const ScalarFunction> g)
        : f_(std::move(f)), g_(std::move(g)) {}
    double value(double x) const override { return f_->value(g_->value(x)); }
    double derivative(double x, int order) const override {
        const double u = g_->value(x);
        const double g1 = g_->derivative(x, 1);
        const double f1 = f_->derivative(u, 1);
        if (order == 1) return f1 * g1;
        const double g2 = g_->derivative(x, 2);
        const double f2 = f_->derivative(u, 2);
        if (order == 2) return f2 * g1 * g1 + f1 * g2;
        if (order == 3) {
            const double g3 = g_->derivative(x, 3);
            const double f3 = f_->derivative(u, 3);
            return f3 * g1 * g1 * g1 + 3.0 * f2 * g1 * g2 + f1 * g3;
        }
        return 0.0;
    }
    bool isConstant() const override { return f_->isConstant() || g_->isConstant(); }

private:
    std::shared_ptr<const ScalarFunction> f_, g_;
};

}  // namespace

std::unique_ptr<ScalarFunction> makeFunction(const FunctionSpec& s) {
    switch (s.kind) {
        case FunctionKind::Constant: return std::make_unique<Constant>(s.value);
        case FunctionKind::Linear: return std::make_unique<Linear>(s.slope, s.intercept);
        case FunctionKind::Spline: return std::make_unique<Spline>(s.x, s.y);
        case FunctionKind::Multiplier:
            return std::make_unique<Multiplier>(s.scale, s.inner.empty() ? std::make_unique<Constant>(0.0)
                                                                          : makeFunction(s.inner.front()));
        case FunctionKind::PiecewiseLinear: return std::make_unique<PiecewiseLinear>(s.x, s.y);
        case FunctionKind::Polynomial: return std::make_unique<Polynomial>(s.coefficients);
        case FunctionKind::NaturalSpline: return std::make_unique<Natural>(s.degree, s.x, s.y);
    }
    return std::make_unique<Constant>(0.0);
}

std::unique_ptr<ScalarFunction> makeConstant(double v) { return std::make_unique<Constant>(v); }

std::unique_ptr<ScalarFunction> compose(std::shared_ptr<const ScalarFunction> outer,
                                        std::shared_ptr<const ScalarFunction> inner) {
    return std::make_unique<Composed>(std::move(outer), std::move(inner));
}

bool isIdentity(const FunctionSpec& s) {
    return s.kind == FunctionKind::Linear && s.slope == 1.0 && s.intercept == 0.0;
}

bool isConstantSpec(const FunctionSpec& s) {
    switch (s.kind) {
        case FunctionKind::Constant: return true;
        case FunctionKind::Linear: return s.slope == 0.0;
        case FunctionKind::Spline: {
            for (double v : s.y)
                if (v != s.y.front()) return false;
            return true;
        }
        case FunctionKind::Multiplier: return s.scale == 0.0 || s.inner.empty() || isConstantSpec(s.inner.front());
        case FunctionKind::PiecewiseLinear:
        case FunctionKind::NaturalSpline:
            return std::all_of(s.y.begin(), s.y.end(), [&](double v) { return v == s.y.front(); });
        case FunctionKind::Polynomial: return makeFunction(s)->isConstant();
    }
    return false;
}

}  // namespace sinew
