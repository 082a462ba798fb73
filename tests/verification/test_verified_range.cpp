// The verified-range table the runs quote in summary.json (dem/verified_range.hpp) must say what
// the verification measures: run its evidence cases again and compare, law by law. A change of the
// force loop that moves an error makes this fail until the table is measured again.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>

#include "tabor/dem/verified_range.hpp"
#include "tabor/verification/harness.hpp"

using namespace tabor;

namespace {
const verification::Case& find(const std::string& name) {
    for (const verification::Case& c : verification::all_cases())
        if (c.name == name) return c;
    throw std::runtime_error("no verification case " + name);
}

/// Worst relative error over quantities and cases, at each swept fraction.
std::array<double, 5> measured_worst(const std::string& evidence, const char* excluded) {
    std::array<double, 5> worst{};
    std::stringstream ss(evidence);
    std::string name;
    while (std::getline(ss, name, ',')) {
        name.erase(0, name.find_first_not_of(' '));
        const verification::CaseResult r = find(name).run(false);
        const nlohmann::json& sweep = r.extra.at("errors_by_fraction");
        for (const nlohmann::json& e : sweep) {
            const double f = e.at("fraction").get<double>();
            const auto it = std::find(dem::kVerifiedFractions.begin(), dem::kVerifiedFractions.end(), f);
            if (it == dem::kVerifiedFractions.end()) continue;
            const std::size_t k = static_cast<std::size_t>(it - dem::kVerifiedFractions.begin());
            for (const auto& [q, v] : e.items())
                if (q != "fraction" && !(excluded && q == excluded)) worst[k] = std::max(worst[k], v.get<double>());
        }
    }
    return worst;
}
}  // namespace

class VerifiedRange : public ::testing::TestWithParam<dem::NormalModel> {};

TEST_P(VerifiedRange, TableMatchesTheVerification) {
    const auto v = dem::verified_law(GetParam());
    ASSERT_TRUE(v.has_value());
    const std::array<double, 5> m = measured_worst(v->evidence, v->excluded);
    double largest_within = 0.0;  // the largest fraction up to which every swept fraction is within 1 %
    bool all_within = true;
    for (std::size_t k = 0; k < m.size(); ++k) {
        // the table rounds to 2 significant digits (and to 1e-4)
        EXPECT_NEAR(v->worst_error[k], m[k], 0.05 * m[k] + 1e-4) << "fraction " << dem::kVerifiedFractions[k];
        all_within = all_within && m[k] <= 0.01;
        if (all_within) largest_within = dem::kVerifiedFractions[k];
    }
    EXPECT_EQ(v->max_fraction_within_1_percent, largest_within);
}

INSTANTIATE_TEST_SUITE_P(Laws, VerifiedRange,
                         ::testing::Values(dem::NormalModel::hertz, dem::NormalModel::jkr_hysteretic, dem::NormalModel::jkr_edem_v1,
                                           dem::NormalModel::dmt, dem::NormalModel::thornton_ning, dem::NormalModel::eepa,
                                           dem::NormalModel::tabulated),
                         [](const ::testing::TestParamInfo<dem::NormalModel>& p) { return std::string(dem::to_string(p.param)); });

TEST(VerificationBlock, FlagsARunOutsideTheRange) {
    dem::Interaction jkr;
    jkr.normal = dem::NormalModel::jkr_hysteretic;
    jkr.work_of_adhesion_j_m2 = 4e-3;
    jkr.sliding_friction = 0.5;
    std::vector<std::string> w;
    const nlohmann::json in = dem::verification_block({jkr}, 0.1, w);
    EXPECT_TRUE(in["within_verified_range"].get<bool>());
    EXPECT_TRUE(w.empty());
    // at 0.2 the hysteretic JKR law is outside (verified to 0.1); friction is verified at 0.2
    const nlohmann::json out = dem::verification_block({jkr}, 0.2, w);
    EXPECT_FALSE(out["within_verified_range"].get<bool>());
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("jkr_hysteretic"), std::string::npos);
    EXPECT_NEAR(out["normal_laws"][0]["error_bound_at_run_fraction"].get<double>(), dem::verified_law(jkr.normal)->worst_error[2], 0.0);
    // at 0.4 friction is outside too
    w.clear();
    dem::verification_block({jkr}, 0.4, w);
    EXPECT_EQ(w.size(), 2u);
    // JKR without adhesion is Hertz in the force loop, and is recorded as such
    jkr.work_of_adhesion_j_m2 = 0.0;
    w.clear();
    const nlohmann::json h = dem::verification_block({jkr}, 0.2, w);
    EXPECT_EQ(h["normal_laws"][0]["law"], "hertz");
    EXPECT_TRUE(h["within_verified_range"].get<bool>());
    EXPECT_TRUE(h["tangential_and_rolling"]["slip_rule_verified"].get<bool>());
}

// The verification covers the default slip rule; spring_capped with tangential damping is flagged.
// Without damping (e = 1) the two rules are the same rule, and nothing is flagged.
TEST(VerificationBlock, FlagsTheUnverifiedSlipRule) {
    dem::Interaction in;
    in.normal = dem::NormalModel::hertz;
    in.sliding_friction = 0.5;
    in.slip_rule = dem::SlipRule::spring_capped;
    std::vector<std::string> w;
    const nlohmann::json j = dem::verification_block({in}, 0.1, w);
    EXPECT_FALSE(j["within_verified_range"].get<bool>());
    EXPECT_FALSE(j["tangential_and_rolling"]["slip_rule_verified"].get<bool>());
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("spring_capped"), std::string::npos);
    in.restitution = 1.0;
    w.clear();
    EXPECT_TRUE(dem::verification_block({in}, 0.1, w)["within_verified_range"].get<bool>());
    EXPECT_TRUE(w.empty());
}
