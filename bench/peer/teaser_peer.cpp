// The peer side of bench/coarse_vs_teaser.sh: TEASER++ (built from its public source, outside
// this project) on one correspondence file, timed the way `loopscope-batch coarse --repeat`
// times ours. Our own program against TEASER++'s public API; compiled only by that script.
//
//   teaser_peer FILE.csv NOISE_BOUND REPEAT THREADS
// FILE.csv: a header line, then rows sx,sy,sz,tx,ty,tz. Prints one JSON object.
#include <teaser/registration.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: teaser_peer FILE.csv NOISE_BOUND REPEAT THREADS\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  std::string line;
  std::getline(in, line);  // header
  std::vector<double> v;
  while (std::getline(in, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    for (double x; ss >> x;) v.push_back(x);
  }
  const long n = static_cast<long>(v.size() / 6);
  Eigen::Matrix<double, 3, Eigen::Dynamic> src(3, n), dst(3, n);
  for (long i = 0; i < n; ++i) {
    src.col(i) << v[6 * i], v[6 * i + 1], v[6 * i + 2];
    dst.col(i) << v[6 * i + 3], v[6 * i + 4], v[6 * i + 5];
  }
  teaser::RobustRegistrationSolver::Params p;
  p.noise_bound = std::atof(argv[2]);
  p.cbar2 = 1.0;
  p.estimate_scaling = false;
  p.rotation_estimation_algorithm = teaser::RobustRegistrationSolver::ROTATION_ESTIMATION_ALGORITHM::GNC_TLS;
  p.rotation_gnc_factor = 1.4;
  p.rotation_max_iterations = 100;
  p.rotation_cost_threshold = 1e-6;
  p.max_clique_num_threads = std::atoi(argv[4]);
  const int repeat = std::max(1, std::atoi(argv[3]));
  std::vector<double> ms;
  teaser::RegistrationSolution solution;
  std::size_t clique = 0, inliers = 0;
  for (int r = 0; r <= repeat; ++r) {  // run 0 warms up and is not counted
    teaser::RobustRegistrationSolver solver(p);
    const auto t0 = std::chrono::steady_clock::now();
    solution = solver.solve(src, dst);
    const double t = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (r > 0) ms.push_back(t);
    clique = solver.getInlierMaxClique().size();
    inliers = solver.getTranslationInliers().size();
  }
  std::sort(ms.begin(), ms.end());
  const auto& R = solution.rotation;
  const auto& t = solution.translation;
  std::printf(
      "{\"median_ms\": %.6f, \"min_ms\": %.6f, \"valid\": %s, \"clique\": %zu, \"translation_inliers\": %zu, "
      "\"T_target_source\": "
      "[[%.12g,%.12g,%.12g,%.12g],[%.12g,%.12g,%.12g,%.12g],[%.12g,%.12g,%.12g,%.12g],[0,0,0,1]]}\n",
      ms[ms.size() / 2], ms.front(), solution.valid ? "true" : "false", clique, inliers, R(0, 0), R(0, 1), R(0, 2),
      t(0), R(1, 0), R(1, 1), R(1, 2), t(1), R(2, 0), R(2, 1), R(2, 2), t(2));
  return 0;
}
