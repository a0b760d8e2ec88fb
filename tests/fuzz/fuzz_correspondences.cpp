// Correspondence CSV (`loopscope-batch coarse`), and what parses through the coarse solver.
#include "FuzzSupport.hpp"
#include "loopscope/core/alignment/CoarseAligner.hpp"
#include "loopscope/core/alignment/CorrespondenceCsv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto c = loopscope::core::parseCorrespondencesCsv(loopscope::fuzz::text(data, size), "fuzz.csv");
  if (!c) return 0;
  if (c->src.size() != c->tgt.size()) std::abort();
  if (c->size() <= 200) {
    loopscope::core::CoarseSettings s;
    s.cliqueTimeBudgetMs = 50.0;
    (void)loopscope::core::alignCoarse(*c, s);
  }
  return 0;
}
