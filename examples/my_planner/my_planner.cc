// A planner written outside the basereact tree: damped least squares at the acceleration level,
//   qdd = A^T (A A^T + lambda^2 I)^-1 (xdd_cmd - h) - null_damping (I - A^+ A) qd,
// over the free joints (A, h: the task model, rows x n), registered as `my-planner`, then the
// whole basereact command line: `my_planner bench example1 --planners my-planner,pseudoinverse`.
#include <basereact/app/main.h>
#include <basereact/model/rollout.h>
#include <basereact/planners/planners.h>

#include <Eigen/Dense>
#include <memory>

namespace {

using namespace basereact;

struct MySettings {
  double lambda = 0.01;      // m (A maps rad/s^2 to m/s^2)
  double null_damping = 20;  // 1/s

  static const SettingsDeclaration<MySettings>& Declaration() {
    static const auto declaration =
        SettingsDeclaration<MySettings>("my-planner")
            .Number("lambda", &MySettings::lambda, AtLeast(0), "m",
                    "damping of the least-squares inverse; 0 = the Moore-Penrose inverse")
            .Number("null_damping", &MySettings::null_damping, AtLeast(0), "1/s",
                    "damping of the self-motion velocity");
    return declaration;
  }
};

class MyPlanner : public Planner {
 public:
  explicit MyPlanner(MySettings settings) : settings_(settings) {}

  void Reset(const PlannerSetup& setup) override {
    setup_ = setup;
    rollout_ = std::make_unique<KinematicRollout>(setup_);
    free_ = FreeJoints(setup_);
  }

  void Plan(const PlannerState& state, JointPlan* plan) override {
    PlanToNextStep(
        setup_, rollout_.get(), state, [this](const RolloutPoint& p) { return Law(p); }, plan);
  }

 private:
  Eigen::VectorXd Law(const RolloutPoint& p) const {
    const int nf = static_cast<int>(free_.size());
    Eigen::MatrixXd A = Columns(p.task.A, free_);
    Eigen::VectorXd qd(nf);
    for (int c = 0; c < nf; ++c) qd(c) = p.qd_a(free_[c]);
    const double l2 = settings_.lambda * settings_.lambda;
    Eigen::MatrixXd AAt = A * A.transpose();
    AAt.diagonal().array() += l2;
    Eigen::VectorXd qdd_f = A.transpose() * AAt.ldlt().solve(p.xdd_cmd - p.task.h);
    Eigen::MatrixXd N = Eigen::MatrixXd::Identity(nf, nf) - PseudoInverse(A) * A;
    qdd_f -= settings_.null_damping * (N * qd);
    Eigen::VectorXd qdd = Eigen::VectorXd::Zero(p.qd_a.size());
    for (int c = 0; c < nf; ++c) qdd(free_[c]) = qdd_f(c);
    return qdd;
  }

  MySettings settings_;
  PlannerSetup setup_;
  std::unique_ptr<KinematicRollout> rollout_;
  std::vector<int> free_;
};

}  // namespace

int main(int argc, char** argv) {
  RegisterPlanner(ArmPlannerEntry<MyPlanner, MySettings>(
      "my-planner", "damped least squares (lambda), self-motion damped (examples/my_planner)"));
  return Main(argc, argv);
}
