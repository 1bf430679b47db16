// ground/export: the seeded random set, the header writer, and the freshness of the
// committed flight/generated/random_seed1.hpp (it must be exactly what the writer makes).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "pinpoint/flight/weights.hpp"
#include "generated/random_seed1.hpp"
#include "weights_header.hpp"

namespace {

namespace fl = pinpoint::flight;
namespace we = pinpoint::ground::weights_export;

std::string read_file(const std::filesystem::path& p) {
  std::ifstream is(p, std::ios::binary);
  std::ostringstream os;
  os << is.rdbuf();
  return os.str();
}

TEST(ExportWeights, RandomSetIsSeededAndValid) {
  auto a = we::random_weights(1);
  auto b = we::random_weights(1);
  auto c = we::random_weights(2);
  EXPECT_EQ(a->content_hash, b->content_hash);
  EXPECT_NE(a->content_hash, c->content_hash);
  EXPECT_EQ(fl::validate_blob(*a), fl::InitStatus::kOk);
  EXPECT_EQ(a->content_hash, fl::generated::random_seed1::kWeightsF32.content_hash);
  const double bound = 1.0 / std::sqrt(static_cast<double>(fl::Gru::kHidden));
  for (float w : a->gru_ih.weight) {
    ASSERT_LE(std::fabs(w), bound);
  }
}

TEST(ExportWeights, CommittedHeaderIsWhatTheWriterProduces) {
  const std::filesystem::path committed =
      std::filesystem::path(PINPOINT_SOURCE_DIR) / "flight/generated/random_seed1.hpp";
  auto f = we::random_weights(1);
  auto q = std::make_unique<fl::WeightBlobQ15>();
  fl::quantise_blob(*f, *q);
  const std::string text = we::weights_header_text(
      *f, *q, "random_seed1", "pinpoint weights --random --seed 1 --out flight/generated/random_seed1.hpp");
  EXPECT_EQ(text, read_file(committed))
      << "regenerate: pinpoint weights --random --seed 1 --out flight/generated/random_seed1.hpp";
}

TEST(ExportWeights, WritesAtomicallyWithTheNamespaceFromTheFileName) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "pinpoint_test_export_weights";
  std::filesystem::remove_all(dir);
  const std::filesystem::path out = dir / "sub" / "my-set 2.hpp";
  auto f = we::random_weights(9);
  we::write_weights_header(out, *f, "test");
  ASSERT_TRUE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir / "sub" / "my-set 2.hpp.tmp"));
  const std::string text = read_file(out);
  EXPECT_NE(text.find("namespace pinpoint::flight::generated::my_set_2 {"), std::string::npos);
  EXPECT_NE(text.find("// provenance: test"), std::string::npos);
  EXPECT_EQ(we::header_name_for("flight/generated/7up.hpp"), "w_7up");
  std::filesystem::remove_all(dir);
  EXPECT_THROW(we::write_weights_header("/proc/definitely/not/writable.hpp", *f, "x"), std::exception);
}

}  // namespace
