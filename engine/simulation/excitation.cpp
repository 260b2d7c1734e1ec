#include "simulation/excitation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "spec/model_error.h"

namespace sinew {

namespace {

class StepExcitation final : public ScalarFunction {
public:
    StepExcitation(double before, double after, double at) : before_(before), after_(after), at_(at) {}
    double value(double t) const override { return t < at_ ? before_ : after_; }
    double derivative(double, int) const override { return 0.0; }

private:
    double before_, after_, at_;
};

class SineExcitation final : public ScalarFunction {
public:
    SineExcitation(double mean, double amplitude, double hz) : mean_(mean), amplitude_(amplitude), w_(2 * M_PI * hz) {}
    double value(double t) const override { return mean_ + amplitude_ * std::sin(w_ * t); }
    double derivative(double t, int order) const override {
        // d^n/dt^n sin(w t) = w^n sin(w t + n pi/2)
        return amplitude_ * std::pow(w_, order) * std::sin(w_ * t + order * M_PI / 2);
    }

private:
    double mean_, amplitude_, w_;
};

class LinearSamples final : public ScalarFunction {
public:
    LinearSamples(std::vector<double> t, std::vector<double> u) : t_(std::move(t)), u_(std::move(u)) {}
    double value(double t) const override {
        if (t <= t_.front()) return u_.front();
        if (t >= t_.back()) return u_.back();
        const size_t k = std::upper_bound(t_.begin(), t_.end(), t) - t_.begin() - 1;
        return u_[k] + (u_[k + 1] - u_[k]) * (t - t_[k]) / (t_[k + 1] - t_[k]);
    }
    double derivative(double t, int order) const override {
        if (order != 1 || t <= t_.front() || t >= t_.back()) return 0.0;
        const size_t k = std::upper_bound(t_.begin(), t_.end(), t) - t_.begin() - 1;
        return (u_[k + 1] - u_[k]) / (t_[k + 1] - t_[k]);
    }

private:
    std::vector<double> t_, u_;
};

std::vector<double> numbers(const std::string& text, const std::string& whole, char separator) {
    std::vector<double> out;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, separator)) {
        size_t used = 0;
        double v = 0;
        try {
            v = std::stod(item, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used == 0 || used != item.size() || !std::isfinite(v))
            throw ModelError(SourceLocation{}, "", "excitation '" + whole + "': '" + item + "' is not a number");
        out.push_back(v);
    }
    return out;
}

std::string boundText(double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

void checkRange(double lo, double hi, const std::string& whole, double min, double max) {
    if (lo < min || hi > max)
        throw ModelError(SourceLocation{}, "",
                         "excitation '" + whole + "' leaves [" + boundText(min) + ", " + boundText(max) + "]");
}

}  // namespace

std::shared_ptr<const ScalarFunction> parseExcitation(const std::string& text) { return parseControl(text, 0.0, 1.0); }

std::shared_ptr<const ScalarFunction> parseControl(const std::string& text, double min, double max) {
    const auto fail = [&](const std::string& why) {
        return ModelError(SourceLocation{}, "",
                          "excitation '" + text + "': " + why + " (expected U, step:U0:U1@T or sin:MEAN:AMPLITUDE:HZ)");
    };
    if (text.rfind("step:", 0) == 0) {
        const std::string rest = text.substr(5);
        const size_t at = rest.find('@');
        if (at == std::string::npos) throw fail("a step needs @T, its time in s");
        const std::vector<double> u = numbers(rest.substr(0, at), text, ':');
        const std::vector<double> t = numbers(rest.substr(at + 1), text, ':');
        if (u.size() != 2 || t.size() != 1) throw fail("a step needs two values and one time");
        checkRange(std::min(u[0], u[1]), std::max(u[0], u[1]), text, min, max);
        return std::make_shared<StepExcitation>(u[0], u[1], t[0]);
    }
    if (text.rfind("sin:", 0) == 0) {
        const std::vector<double> p = numbers(text.substr(4), text, ':');
        if (p.size() != 3) throw fail("a sinusoid needs mean, amplitude and frequency");
        checkRange(p[0] - std::fabs(p[1]), p[0] + std::fabs(p[1]), text, min, max);
        if (!(p[2] >= 0)) throw fail("the frequency must be >= 0 Hz");
        return std::make_shared<SineExcitation>(p[0], p[1], p[2]);
    }
    const std::vector<double> u = numbers(text, text, '\0');
    if (u.size() != 1) throw fail("not a number");
    checkRange(u[0], u[0], text, min, max);
    return makeConstant(u[0]);
}

std::shared_ptr<const ScalarFunction> piecewiseLinear(std::vector<double> t, std::vector<double> u) {
    if (t.empty() || t.size() != u.size()) throw std::invalid_argument("excitation samples: need as many u as t, >= 1");
    for (size_t i = 1; i < t.size(); ++i)
        if (!(t[i] > t[i - 1])) throw std::invalid_argument("excitation samples: time must increase strictly");
    return std::make_shared<LinearSamples>(std::move(t), std::move(u));
}

}  // namespace sinew
