// numpy's Generator(PCG64(SeedSequence(seed))) against numbers numpy 1.24
// (Debian 12's python3-numpy) printed for seeds 0, 1, 12345, 2^32, 2^64 - 1
// and 2^70 + 5: the pools, generate_state, raw outputs, random(), uniform()
// as CartPole's reset draws it, and integers() over ranges on both paths.
#include "rl/numpy/generator.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

namespace rl::numpy {
namespace {

struct Expected {
  std::vector<std::uint32_t> entropy;  ///< the seed's 32-bit words
  std::vector<std::uint32_t> pool;
  std::vector<std::uint64_t> state;  ///< generate_state(4, np.uint64)
  std::vector<std::uint64_t> raw;    ///< PCG64(seed).random_raw(3)
  std::vector<double> random;        ///< default_rng(seed).random(3)
  std::vector<double> uniform;       ///< default_rng(seed).uniform(-0.05, 0.05, size=4)
  /// One default_rng(seed), integers(0, n) for n in kRanges, in turn.
  std::vector<std::int64_t> integers;
};

const std::vector<std::int64_t> kRanges{
    1, 2, 3, 4, 16, 1000, 1LL << 31, 1LL << 32, (1LL << 32) + 1, 1LL << 40, 1LL << 62};

const std::vector<Expected>& expected() {
  static const std::vector<Expected> cases{
      {{0},
       {4265667335, 1328953910, 1320288413, 3365567143},
       {15793235383387715774ULL, 12390638538380655177ULL, 2361836109651742017ULL,
        3188717715514472916ULL},
       {11749869230777074271ULL, 4976686463289251617ULL, 755828109848996024ULL},
       {0.6369616873214543, 0.2697867137638703, 0.04097352393619469},
       {0.013696168732145436, -0.02302132862361297, -0.045902647606380534, -0.04834723644714709},
       {0, 1, 1, 2, 4, 307, 87989972, 323153949, 3492969080, 1003585370534, 2797613725383355551}},
      {{1},
       {2704793989, 232979121, 2500767352, 1423772289},
       {7434755675892716031ULL, 10007452063617845036ULL, 5266248848659119178ULL,
        15045448681910192573ULL},
       {9441442522235856127ULL, 17532960557476522086ULL, 2659275481604167885ULL},
       {0.5118216247002567, 0.9504636963259353, 0.14415961271963373},
       {0.0011821624700256717, 0.045046369632593536, -0.03558403872803663, 0.04486494471372439},
       {0, 0, 1, 3, 15, 34, 309580411, 3534516178, 1339305888, 465452352990, 3817104479337814857}},
      {{12345},
       {4069775156, 4251353637, 4182767765, 2267058336},
       {13091511679009522556ULL, 13538552136045918767ULL, 7269824232120749972ULL,
        4520223790601600371ULL},
       {4193609425186963869ULL, 5843160025838961886ULL, 14708796524633321433ULL},
       {0.22733602246716966, 0.31675833970975287, 0.7973654573327341},
       {-0.027266397753283034, -0.018324166029024716, 0.029736545733273417, 0.017625467075097462},
       {0, 1, 0, 3, 5, 204, 1712329281, 2760304912, 1679802729, 365932783574, 2759212113620760935}},
      {{0, 1},  // 2^32
       {3774083058, 3704433742, 401706016, 2609690843},
       {5836529245451711556ULL, 8811601478698894690ULL, 4323349454413245209ULL,
        13668837544996263139ULL},
       {16412783775159424549ULL, 10277383025879800780ULL, 14774146505460541886ULL},
       {0.8897387912781343, 0.5571380502062263, 0.8009080868919721},
       {0.03897387912781343, 0.005713805020622631, 0.03009080868919721, 0.04565138174753386},
       {0, 1, 2, 3, 8, 302, 1719937020, 982227334, 251750195, 259925313296, 3633142498073612695}},
      {{0xFFFFFFFF, 0xFFFFFFFF},  // 2^64 - 1
       {4210289908, 4195322160, 3925383783, 237228537},
       {12591116029944179981ULL, 1268942265879420026ULL, 1998214320288580263ULL,
        12063755697402456310ULL},
       {12544278110101001871ULL, 15593249672699323225ULL, 136562751618339402ULL},
       {0.6800266789616931, 0.8453117585624743, 0.007403081599260064},
       {0.018002667896169305, 0.03453117585624743, -0.049259691840074, 0.039456812643914735},
       {0, 1, 2, 3, 13, 358, 15897996, 430058929, 553901464, 350566649421, 2718470606015438236}},
      {{5, 0, 64},  // 2^70 + 5: more words than fit in 64 bits
       {3196512354, 85443530, 3968373662, 1654568391},
       {726263078096862806ULL, 7809400558599790184ULL, 11174137857383931066ULL,
        8975618194489585486ULL},
       {3587524521391444381ULL, 4998030414649775796ULL, 10947254250127787920ULL},
       {0.19448009399688115, 0.2709437716855956, 0.5934518420369859},
       {-0.030551990600311885, -0.022905622831440445, 0.009345184203698585, -0.034580719448816424},
       {0, 0, 0, 1, 4, 299, 1274428126, 4088051244, 1900283383, 514254457715, 3378986946549401513}},
  };
  return cases;
}

TEST(NumpyGenerator_Reference, SeedSequencePoolsAndStatesMatchNumpy) {
  for (const auto& c : expected()) {
    const SeedSequence seed(c.entropy);
    EXPECT_EQ(seed.pool(), c.pool) << c.entropy[0];
    EXPECT_EQ(seed.generate_state64(4), c.state) << c.entropy[0];
  }
  EXPECT_EQ(SeedSequence(std::uint64_t{1} << 32).pool(), SeedSequence({0, 1}).pool());
  EXPECT_EQ(SeedSequence(~std::uint64_t{0}).pool(), SeedSequence({0xFFFFFFFF, 0xFFFFFFFF}).pool());
}

TEST(NumpyGenerator_Reference, RawOutputsRandomAndUniformMatchNumpy) {
  for (const auto& c : expected()) {
    Pcg64 bits{SeedSequence(c.entropy)};
    for (std::uint64_t raw : c.raw) EXPECT_EQ(bits.next64(), raw) << c.entropy[0];
    Generator random{SeedSequence(c.entropy)};
    for (double value : c.random) EXPECT_EQ(random.random(), value) << c.entropy[0];
    Generator uniform{SeedSequence(c.entropy)};
    for (double value : c.uniform) EXPECT_EQ(uniform.uniform(-0.05, 0.05), value);
  }
}

TEST(NumpyGenerator_Reference, IntegersMatchNumpyOnBothPaths) {
  for (const auto& c : expected()) {
    Generator generator{SeedSequence(c.entropy)};
    std::vector<std::int64_t> drawn;
    for (std::int64_t n : kRanges) drawn.push_back(generator.integers(0, n));
    EXPECT_EQ(drawn, c.integers) << c.entropy[0];
  }
  Generator generator(0);
  EXPECT_EQ(generator.integers(-5, -4), -5);
  EXPECT_THROW(generator.integers(3, 3), std::invalid_argument);
}

TEST(NumpyGenerator_Reference, PermutationShuffleAndChoiceMatchNumpy) {
  struct Case {
    std::uint64_t seed;
    std::vector<std::int64_t> permutation10, permutation3;  ///< one generator, in turn
    std::vector<int> shuffled7;                             ///< shuffle(list(range(7)))
    std::vector<std::int64_t> weighted;  ///< choice(4, p=[.1, .2, .3, .4]) six times
    std::vector<std::int64_t> uniform;   ///< choice(5) six times
  };
  const std::vector<Case> cases{
      {0,
       {4, 6, 2, 7, 3, 5, 9, 0, 8, 1},
       {0, 2, 1},
       {2, 4, 3, 6, 5, 0, 1},
       {3, 1, 0, 0, 3, 3},
       {4, 3, 2, 1, 1, 0}},
      {1,
       {8, 4, 7, 0, 1, 2, 5, 9, 6, 3},
       {2, 1, 0},
       {5, 0, 1, 4, 2, 6, 3},
       {2, 3, 1, 3, 2, 2},
       {2, 2, 3, 4, 0, 0}},
      {12345,
       {4, 8, 1, 3, 7, 9, 6, 0, 2, 5},
       {2, 1, 0},
       {4, 3, 0, 2, 1, 6, 5},
       {1, 2, 3, 3, 2, 2},
       {3, 1, 3, 1, 1, 3}},
  };
  for (const auto& c : cases) {
    Generator permuting(c.seed);
    EXPECT_EQ(permuting.permutation(10), c.permutation10) << c.seed;
    EXPECT_EQ(permuting.permutation(3), c.permutation3) << c.seed;
    Generator shuffling(c.seed);
    std::vector<int> values{0, 1, 2, 3, 4, 5, 6};
    shuffling.shuffle(values);
    EXPECT_EQ(values, c.shuffled7) << c.seed;
    Generator weighted(c.seed), uniform(c.seed);
    for (std::size_t i = 0; i < 6; ++i) {
      EXPECT_EQ(weighted.choice({0.1, 0.2, 0.3, 0.4}), c.weighted[i]) << c.seed << " " << i;
      EXPECT_EQ(uniform.choice(5), c.uniform[i]) << c.seed << " " << i;
    }
  }
  Generator generator(0);
  EXPECT_THROW(generator.choice(std::vector<double>{0.5, 0.4}), std::invalid_argument);
  EXPECT_THROW(generator.choice(std::vector<double>{1.5, -0.5}), std::invalid_argument);
  EXPECT_THROW(generator.choice(std::vector<double>{}), std::invalid_argument);
  EXPECT_TRUE(generator.permutation(0).empty());
}

TEST(NumpyGenerator_Unit, ASavedGeneratorContinuesExactly) {
  Generator generator(7);
  generator.integers(0, 10);  // leaves a buffered half
  std::stringstream saved;
  generator.save(saved);
  Generator copy(0);
  copy.load(saved);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(copy.integers(0, 1000), generator.integers(0, 1000)) << i;
    EXPECT_EQ(copy.random(), generator.random()) << i;
  }
  std::stringstream broken("1 2 3");
  EXPECT_THROW(copy.load(broken), std::runtime_error);
}

TEST(NumpyGenerator_Unit, EnvRandomReseedsOnASeedAndContinuesWithout) {
  EnvRandom random;
  EXPECT_THROW(*random, std::logic_error) << "no draw before the first reset";
  const double first = random.reset(0).random();
  const double second = random.reset(std::nullopt).random();
  Generator reference(0);
  EXPECT_EQ(first, reference.random());
  EXPECT_EQ(second, reference.random()) << "a reset without a seed continues the stream";
  EXPECT_EQ(random.reset(0).random(), first) << "a seed starts it again";
  std::stringstream saved;
  random.save(saved);
  EnvRandom copy;
  copy.load(saved);
  EXPECT_EQ(copy->random(), random->random());
}

}  // namespace
}  // namespace rl::numpy
