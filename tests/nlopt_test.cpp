// NLopt's global optimisers and local polish on the HRP-2 gain problem: what they return is an
// individual they evaluated (its fitness is the evaluation of its genes, within the bounds, the
// best they saw), a seed fixes the run, a polish never makes the champion worse, and a bad
// algorithm name is an InputError that names it.
#include "support/hrp2_gain_problem.hpp"

#include <jointly/core/error.hpp>
#include <jointly/evolve/nlopt_optimizer.hpp>

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace jointly {
namespace {

struct Hrp2Problem : testing::Hrp2GainProblem {
  Hrp2Problem()
      : Hrp2GainProblem(testing::few_targets("nlopt_test", {Vec3(0.3, -0.3, 0.8), Vec3(0.25, -0.15, 0.05)}),
                        FitnessKind::time) {}
};

const Hrp2Problem& hrp2_problem() {
  static const Hrp2Problem p;
  return p;
}

// Every progress report: (evaluations so far, best fitness so far).
struct Progress {
  std::vector<std::pair<long, double>> reports;
  NloptProgress callback() {
    return [this](long evaluations, const Individual& best) { reports.emplace_back(evaluations, best.evaluation.fitness); };
  }
};

// The reports count the evaluations one by one, within the budget, and the best never gets worse.
void expect_consistent_progress(const Progress& p, long budget) {
  ASSERT_FALSE(p.reports.empty());
  EXPECT_LE(static_cast<long>(p.reports.size()), budget);
  for (std::size_t k = 0; k < p.reports.size(); ++k) {
    EXPECT_EQ(p.reports[k].first, static_cast<long>(k) + 1);
    if (k > 0) {
      EXPECT_LE(p.reports[k].second, p.reports[k - 1].second) << "report " << k;
    }
  }
}

void expect_within_bounds(const GainProblem& problem, const Genes& genes) {
  ASSERT_EQ(genes.size(), problem.dimension());
  for (std::size_t g = 0; g < genes.size(); ++g) {
    EXPECT_GE(genes[g], problem.lower()) << "gene " << g;
    EXPECT_LE(genes[g], problem.upper()) << "gene " << g;
  }
}

class NloptGlobal : public ::testing::TestWithParam<std::string> {};

TEST_P(NloptGlobal, ReturnsTheBestIndividualItEvaluated) {
  const Hrp2Problem& h = hrp2_problem();
  NloptSettings settings;
  settings.algorithm = GetParam();
  settings.evaluations = 40;
  Progress progress;
  const Individual best = nlopt_minimize(h.problem, settings, 7, h.default_genes, progress.callback());
  expect_consistent_progress(progress, settings.evaluations);
  EXPECT_EQ(best.evaluation.fitness, progress.reports.back().second);
  // ESCH, CRS2 and ISRES (NLopt 2.7) put the start in their initial population and evaluate it
  // first, so nothing worse than the start comes back.
  EXPECT_EQ(progress.reports.front().second, h.problem.evaluate(h.default_genes).fitness);
  EXPECT_LE(best.evaluation.fitness, progress.reports.front().second);
  expect_within_bounds(h.problem, best.genes);
  // The returned evaluation is the one of the returned genes (evaluation is deterministic).
  const Evaluation again = h.problem.evaluate(best.genes);
  EXPECT_EQ(best.evaluation.fitness, again.fitness);
  EXPECT_EQ(best.evaluation.reached, again.reached);
  EXPECT_EQ(best.evaluation.episodes, 2);
}

TEST_P(NloptGlobal, SameSeedSameGenes) {
  const Hrp2Problem& h = hrp2_problem();
  NloptSettings settings;
  settings.algorithm = GetParam();
  settings.evaluations = 15;
  const Individual a = nlopt_minimize(h.problem, settings, 42, h.default_genes);
  const Individual b = nlopt_minimize(h.problem, settings, 42, h.default_genes);
  ASSERT_EQ(a.genes.size(), b.genes.size());
  for (std::size_t g = 0; g < a.genes.size(); ++g) EXPECT_EQ(a.genes[g], b.genes[g]) << "gene " << g;  // bitwise
  EXPECT_EQ(a.evaluation.fitness, b.evaluation.fitness);
}

INSTANTIATE_TEST_SUITE_P(Algorithms, NloptGlobal, ::testing::Values("esch", "crs2", "isres"),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(NloptPolish, NeverWorseThanTheChampion) {
  const Hrp2Problem& h = hrp2_problem();
  const Individual champion{h.default_genes, h.problem.evaluate(h.default_genes)};
  for (const std::string algorithm : {"bobyqa", "sbplx"}) {
    SCOPED_TRACE(algorithm);
    Progress progress;
    const Individual polished = nlopt_polish(h.problem, champion, algorithm, 30, progress.callback());
    expect_consistent_progress(progress, 30);
    EXPECT_LE(progress.reports.front().second, champion.evaluation.fitness);  // the champion counts from the start
    EXPECT_LE(polished.evaluation.fitness, champion.evaluation.fitness);
    EXPECT_EQ(polished.evaluation.fitness, progress.reports.back().second);
    EXPECT_EQ(polished.evaluation.fitness, h.problem.evaluate(polished.genes).fitness);
    expect_within_bounds(h.problem, polished.genes);
  }
}

TEST(NloptPolish, NoBudgetReturnsTheChampion) {
  const Hrp2Problem& h = hrp2_problem();
  Individual champion{h.default_genes, {}};
  champion.evaluation.fitness = 123.0;  // not evaluated again
  const Individual same = nlopt_polish(h.problem, champion, "bobyqa", 0);
  EXPECT_EQ(same.genes, champion.genes);
  EXPECT_EQ(same.evaluation.fitness, 123.0);
}

// An error message that names the bad value.
template <typename F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

TEST(NloptInput, UnknownAlgorithmIsAnInputErrorNamingIt) {
  const Hrp2Problem& h = hrp2_problem();
  NloptSettings settings;
  settings.algorithm = "simplex-ish";
  const std::string global = input_error([&] { nlopt_minimize(h.problem, settings, 1, h.default_genes); });
  EXPECT_NE(global.find("'simplex-ish'"), std::string::npos) << global;
  EXPECT_NE(global.find("esch"), std::string::npos) << global;

  const Individual champion{h.default_genes, {}};
  const std::string local = input_error([&] { nlopt_polish(h.problem, champion, "newton", 10); });
  EXPECT_NE(local.find("'newton'"), std::string::npos) << local;
  EXPECT_NE(local.find("bobyqa"), std::string::npos) << local;
}

TEST(NloptInput, NoBudgetIsAnInputError) {
  const Hrp2Problem& h = hrp2_problem();
  NloptSettings settings;
  settings.evaluations = 0;
  const std::string message = input_error([&] { nlopt_minimize(h.problem, settings, 1, h.default_genes); });
  EXPECT_NE(message.find("optimizer.evaluations"), std::string::npos) << message;
}

TEST(NloptInput, Crs2PopulationBelowDimensionPlusOneIsAnInputError) {
  const Hrp2Problem& h = hrp2_problem();
  NloptSettings settings;
  settings.algorithm = "crs2";
  settings.population = 8;
  const std::string message = input_error([&] { nlopt_minimize(h.problem, settings, 1, h.default_genes); });
  EXPECT_NE(message.find("optimizer.population"), std::string::npos) << message;
  EXPECT_NE(message.find(std::to_string(h.problem.dimension() + 1)), std::string::npos) << message;
}

// An exception from the progress callback (e.g. a user's cancel) comes out as it was thrown,
// not as NLopt's generic failure.
TEST(NloptInput, CallbackExceptionPropagatesUnchanged) {
  const Hrp2Problem& h = hrp2_problem();
  NloptSettings settings;
  settings.evaluations = 10;
  struct Cancelled : std::runtime_error {
    using std::runtime_error::runtime_error;
  };
  EXPECT_THROW(nlopt_minimize(h.problem, settings, 1, h.default_genes, [](long, const Individual&) { throw Cancelled("cancelled"); }),
               Cancelled);
}

}  // namespace
}  // namespace jointly
