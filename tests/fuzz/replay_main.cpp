// Runs a fuzz target over files and folders of inputs (its corpus: seeds and every input that
// once crashed), so the targets are regression tests in every build, without libFuzzer.
//
//   TARGET_replay CORPUS...                               replay every input once
//   TARGET_replay CORPUS... --mutate-seconds S [--seed N] [--dict FILE] [--last-input PATH]
//
// With --mutate-seconds the inputs are then mutated at random for S seconds (bit flips,
// interesting bytes, inserted, deleted and repeated ranges, splices of two inputs, dictionary
// tokens), each mutant run through the target. This is not coverage-guided fuzzing (that is
// libFuzzer, the `fuzz` preset: clang), but in the sanitizer build it runs every parser on a few
// hundred thousand damaged files in a CI-sized time. Each mutant is written to --last-input
// before it runs, so the input of a crash is on disk; the same seed gives the same mutants.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// libFuzzer's dictionary format: one token a line, `name="value"` or `"value"`, \\, \" and \xNN escapes.
std::vector<Bytes> readDictionary(const std::string& path) {
  std::vector<Bytes> tokens;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    const auto open = line.find('"'), close = line.rfind('"');
    if (line.empty() || line[0] == '#' || open == std::string::npos || close <= open) continue;
    Bytes token;
    for (std::size_t i = open + 1; i < close; ++i) {
      if (line[i] == '\\' && i + 1 < close) {
        if (line[i + 1] == 'x' && i + 3 < close) {
          token.push_back(static_cast<std::uint8_t>(std::stoi(line.substr(i + 2, 2), nullptr, 16)));
          i += 3;
        } else {
          token.push_back(static_cast<std::uint8_t>(line[++i]));
        }
      } else {
        token.push_back(static_cast<std::uint8_t>(line[i]));
      }
    }
    if (!token.empty()) tokens.push_back(token);
  }
  return tokens;
}

class Mutator {
 public:
  Mutator(std::uint64_t seed, std::vector<Bytes> dictionary) : rng_(seed), dict_(std::move(dictionary)) {}

  Bytes mutate(const std::vector<Bytes>& inputs) {
    Bytes b = inputs[pick(inputs.size())];
    const std::size_t steps = 1 + pick(8);
    for (std::size_t s = 0; s < steps; ++s) step(b, inputs);
    if (b.size() > kMaxSize) b.resize(kMaxSize);
    return b;
  }

 private:
  static constexpr std::size_t kMaxSize = 1 << 20;
  std::size_t pick(std::size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }

  void step(Bytes& b, const std::vector<Bytes>& inputs) {
    static const std::uint8_t kInteresting[] = {0, 1, 0x7f, 0x80, 0xff, '0', '9', '-', '.', ' ', '\n', 'e'};
    const std::size_t at = pick(b.size() + 1);
    switch (pick(dict_.empty() ? 7 : 8)) {
      case 0:  // flip a bit
        if (!b.empty()) b[pick(b.size())] ^= static_cast<std::uint8_t>(1u << pick(8));
        break;
      case 1:  // an interesting byte
        if (!b.empty()) b[pick(b.size())] = kInteresting[pick(sizeof(kInteresting))];
        break;
      case 2: {  // insert random bytes
        const std::size_t n = 1 + pick(16);
        Bytes r(n);
        for (auto& x : r) x = static_cast<std::uint8_t>(pick(256));
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), r.begin(), r.end());
        break;
      }
      case 3: {  // delete a range
        if (b.empty()) break;
        const std::size_t from = pick(b.size()), n = 1 + pick(std::min<std::size_t>(b.size() - from, 64));
        b.erase(b.begin() + static_cast<std::ptrdiff_t>(from), b.begin() + static_cast<std::ptrdiff_t>(from + n));
        break;
      }
      case 4: {  // repeat a range
        if (b.empty()) break;
        const std::size_t from = pick(b.size()), n = 1 + pick(std::min<std::size_t>(b.size() - from, 256));
        const Bytes copy(b.begin() + static_cast<std::ptrdiff_t>(from),
                         b.begin() + static_cast<std::ptrdiff_t>(from + n));
        for (std::size_t k = 1 + pick(4); k > 0; --k)
          b.insert(b.begin() + static_cast<std::ptrdiff_t>(pick(b.size() + 1)), copy.begin(), copy.end());
        break;
      }
      case 5: {  // splice: this input's head, another's tail
        const Bytes& other = inputs[pick(inputs.size())];
        const std::size_t from = pick(other.size() + 1);
        b.resize(at);
        b.insert(b.end(), other.begin() + static_cast<std::ptrdiff_t>(from), other.end());
        break;
      }
      case 6: {  // a number's digits: lengths, counts and sizes in headers
        const std::string digits = std::to_string(pick(2) ? pick(100) : std::uint64_t(1) << pick(64));
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), digits.begin(), digits.end());
        break;
      }
      default: {  // a dictionary token
        const Bytes& t = dict_[pick(dict_.size())];
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), t.begin(), t.end());
      }
    }
  }

  std::mt19937_64 rng_;
  std::vector<Bytes> dict_;
};

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  double mutateSeconds = 0.0;
  std::uint64_t seed = 1;
  std::string dictPath, lastInput = (fs::temp_directory_path() / "loopscope-fuzz-last-input").string();
  std::vector<Bytes> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mutate-seconds" && i + 1 < argc) {
      mutateSeconds = std::stod(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::stoull(argv[++i]);
    } else if (a == "--dict" && i + 1 < argc) {
      dictPath = argv[++i];
    } else if (a == "--last-input" && i + 1 < argc) {
      lastInput = argv[++i];
    } else if (fs::is_directory(a)) {
      std::vector<fs::path> files;
      for (const auto& e : fs::recursive_directory_iterator(a))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) inputs.push_back(readFile(f));
    } else {
      inputs.push_back(readFile(a));
    }
  }
  for (const Bytes& b : inputs) LLVMFuzzerTestOneInput(b.data(), b.size());
  std::cout << "replayed " << inputs.size() << " inputs" << std::endl;
  if (inputs.empty()) return 1;
  if (mutateSeconds <= 0.0) return 0;

  Mutator mutator(seed, dictPath.empty() ? std::vector<Bytes>{} : readDictionary(dictPath));
  std::cout << "mutating for " << mutateSeconds << " s (seed " << seed << "); each input is written to " << lastInput
            << " before it runs" << std::endl;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(mutateSeconds);
  std::size_t runs = 0;
  while (std::chrono::steady_clock::now() < end) {
    const Bytes b = mutator.mutate(inputs);
    {
      std::ofstream out(lastInput, std::ios::binary | std::ios::trunc);
      out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    }
    LLVMFuzzerTestOneInput(b.data(), b.size());
    ++runs;
  }
  std::cout << "ran " << runs << " mutated inputs in " << mutateSeconds << " s, no crash" << std::endl;
  return 0;
}
