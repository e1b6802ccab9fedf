// The resumable training run both trainings share (checkpoint.hpp): a run
// goes on where its checkpoint stopped, with the optimizer's own state; a
// checkpoint or a finished model of another run is never taken for it.
#include <gtest/gtest.h>
#include <torch/torch.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "daf/model/checkpoint.hpp"
#include "daf/model/model_file.hpp"

namespace {

namespace fs = std::filesystem;
using daf::model::Checkpoint;

struct Training {
  torch::Tensor w = torch::full({2}, 1.0, torch::requires_grad());
  torch::optim::SGD opt{{w}, torch::optim::SGDOptions(0.1).momentum(0.9)};
  void step() {  // one step on (w - 3)^2: momentum makes the optimizer's state matter
    opt.zero_grad();
    (w - 3).pow(2).sum().backward();
    opt.step();
  }
};

TEST(Checkpoint, ARunGoesOnWithItsOptimizerAndRefusesAnotherRunsState) {
  const fs::path out = fs::temp_directory_path() / ("ckpt_" + std::to_string(getpid()));
  fs::remove_all(out);
  const nlohmann::json key = {{"config", 1}};
  Training a;
  {
    Checkpoint c(out.string(), key);
    EXPECT_FALSE(c.finished());
    c.open();
    EXPECT_FALSE(c.resuming());
    EXPECT_EQ(c.restore(a.opt), 0);
    a.step();
    fs::create_directories(c.dir());  // where the model would save its weights
    c.commit(a.opt, 1, 2.5, {{"epoch", 1}});
    EXPECT_DOUBLE_EQ(c.seconds(), 2.5);
  }
  // A second session: the same run goes on from epoch 1 with the momentum.
  Training b;  // the weights as the model would load them from the checkpoint
  {
    torch::NoGradGuard no_grad;
    b.w.copy_(a.w);
  }
  Checkpoint c(out.string(), key);
  c.open();
  ASSERT_TRUE(c.resuming());
  EXPECT_EQ(c.restore(b.opt), 1);
  EXPECT_DOUBLE_EQ(c.seconds(), 2.5);
  ASSERT_EQ(c.history().size(), 1u);
  EXPECT_EQ(c.history()[0]["epoch"], 1);
  a.step();
  b.step();
  EXPECT_TRUE(torch::allclose(a.w, b.w)) << "the resumed step differs: the optimizer's momentum was not restored";
  c.commit(b.opt, 2, 1.5, {{"epoch", 2}});
  EXPECT_DOUBLE_EQ(c.seconds(), 4.0);
  EXPECT_EQ(c.history().size(), 2u);

  // Another run's key: its checkpoint is refused by name.
  Checkpoint other(out.string(), {{"config", 2}});
  try {
    other.open();
    FAIL() << "another run's checkpoint was taken";
  } catch (const daf::model::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("a checkpoint of a different config or dataset"), std::string::npos) << e.what();
  }
  // A finished model is this run's only when its manifest names this run.
  std::ofstream(out / "manifest.json") << nlohmann::json{{"run_key", key}}.dump();
  EXPECT_TRUE(Checkpoint(out.string(), key).finished());
  EXPECT_FALSE(Checkpoint(out.string(), {{"config", 2}}).finished());
  c.remove();
  EXPECT_FALSE(fs::exists(c.dir()));
  fs::remove_all(out);
}

// The schedule by hand: base at epoch 0, base * f at the end, the mean of
// the two half-way.
TEST(Checkpoint, TheCosineScheduleRunsFromTheBaseRateToItsFinalFraction) {
  EXPECT_DOUBLE_EQ(daf::model::cosine_learning_rate(0.01, 0.1, 0, 10), 0.01);
  EXPECT_NEAR(daf::model::cosine_learning_rate(0.01, 0.1, 10, 10), 0.001, 1e-15);
  EXPECT_NEAR(daf::model::cosine_learning_rate(0.01, 0.1, 5, 10), 0.0055, 1e-15);
  Training r;
  const double lr = daf::model::set_cosine_learning_rate<torch::optim::SGD, torch::optim::SGDOptions>(r.opt, 0.01, 0.1, 5, 10);
  EXPECT_NEAR(static_cast<torch::optim::SGDOptions&>(r.opt.param_groups()[0].options()).lr(), lr, 1e-15);
}

}  // namespace
