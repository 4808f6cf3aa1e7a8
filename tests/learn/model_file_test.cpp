// SPDX-License-Identifier: MIT
#include "magex/learn/model_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <variant>

#include "learn_test_util.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/learn/node_features.hpp"
#include "test_support.hpp"

namespace magex::learn {
namespace {

using ::testing::HasSubstr;

std::string load_error(const std::filesystem::path& path,
                       const std::optional<ChebGcnConfig>& expected = std::nullopt) {
  try {
    load_model(path, expected);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ModelFile, RoundTripGivesIdenticalQValues) {
  const auto dir = magex::testing::make_temp_dir("learn_model");
  ChebGcnConfig config;
  config.feature_set = "extended";
  config.input_features = 7;
  config.layer_widths = {16, 8, 4};
  const ChebGcn net(config, 123);
  save_model(dir / "model.json", net);
  const ChebGcn loaded = load_model(dir / "model.json", config);
  EXPECT_EQ(loaded.config(), config);
  ASSERT_EQ(loaded.parameter_count(), net.parameter_count());
  EXPECT_TRUE(std::equal(net.parameters().begin(), net.parameters().end(),
                         loaded.parameters().begin()));
  const ScaledLaplacian graph = testing::random_laplacian(15, 0.2, 4);
  const FeatureMatrix x = testing::random_features(15, 7, 5);
  ChebGcn::Workspace ws;
  ChebGcn::Vector a, b;
  net.q_values(graph, x, ws, a);
  loaded.q_values(graph, x, ws, b);
  for (int v = 0; v < 15; ++v) EXPECT_EQ(a(v), b(v));  // bitwise
}

TEST(ModelFile, MissingFileIsOneInputError) {
  const auto dir = magex::testing::make_temp_dir("learn_model");
  EXPECT_THAT(load_error(dir / "absent.json"), HasSubstr("absent.json: no such file"));
}

TEST(ModelFile, TruncatedFileIsOneInputError) {
  const auto dir = magex::testing::make_temp_dir("learn_model");
  save_model(dir / "model.json", ChebGcn(ChebGcnConfig{}, 1));
  const std::string text = read_file(dir / "model.json");
  write_file_atomic(dir / "cut.json", text.substr(0, text.size() / 2));
  EXPECT_THAT(load_error(dir / "cut.json"), HasSubstr("cut.json: truncated or malformed model file"));
  write_file_atomic(dir / "empty.json", "");
  EXPECT_THAT(load_error(dir / "empty.json"), HasSubstr("truncated or malformed"));
}

TEST(ModelFile, MismatchedFeaturesOrderOrWidthsIsOneClearError) {
  const auto dir = magex::testing::make_temp_dir("learn_model");
  ChebGcnConfig built;
  built.feature_set = "paper+distance";
  built.input_features = 5;
  save_model(dir / "model.json", ChebGcn(built, 1));
  const std::string where = (dir / "model.json").string();
  EXPECT_EQ(load_error(dir / "model.json", ChebGcnConfig{}),
            where + ": built for 5 input features (feature set 'paper+distance'), the options ask "
                    "for 4 (feature set 'paper')");
  ChebGcnConfig other_k = built;
  other_k.chebyshev_order = 2;
  EXPECT_EQ(load_error(dir / "model.json", other_k),
            where + ": built for Chebyshev order K = 3, the options ask for K = 2");
  ChebGcnConfig other_widths = built;
  other_widths.layer_widths = {64, 64};
  EXPECT_EQ(load_error(dir / "model.json", other_widths),
            where + ": built with layer widths [32, 32], the options ask for [64, 64]");
  EXPECT_EQ(load_error(dir / "model.json", built), "no error");
}

TEST(ModelFile, TamperedContentsAreRejected) {
  const auto dir = magex::testing::make_temp_dir("learn_model");
  save_model(dir / "model.json", ChebGcn(ChebGcnConfig{}, 1));
  std::string text = read_file(dir / "model.json");
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string copy = text;
    const auto at = copy.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    copy.replace(at, from.size(), to);
    write_file_atomic(dir / "bad.json", copy);
    return load_error(dir / "bad.json");
  };
  EXPECT_THAT(replace("\"format_version\":1", "\"format_version\":9"),
              HasSubstr("format version 9, this build reads 1"));
  EXPECT_THAT(replace("\"parameters\":[", "\"parameters\":[1.0,"),
              HasSubstr("holds 3554 parameters, expected 3553"));
  EXPECT_THAT(replace("\"parameters\":[", "\"parameters\":[\"x\","), HasSubstr("holds 3554"));
  EXPECT_THAT(replace("\"chebyshev_order\":3", "\"chebyshev_order\":\"3\""),
              HasSubstr("field 'chebyshev_order' has the wrong type"));
  EXPECT_THAT(replace("\"format\":\"magex-chebgcn\"", "\"format\":\"other\""),
              HasSubstr("format 'other', expected 'magex-chebgcn'"));
  write_file_atomic(dir / "array.json", "[1, 2]");
  EXPECT_THAT(load_error(dir / "array.json"), HasSubstr("expected a JSON object"));
}

// A switched model keeps both networks bit for bit and its threshold; it is not one network, its
// halves must read one state and act by one rule, and its own fields are checked.
TEST(ModelFile, SwitchedModelRoundTripsAndRefusesHalvesThatDisagree) {
  const auto dir = magex::testing::make_temp_dir("learn_model_switch");
  ChebGcnConfig sparse_shape;
  sparse_shape.chebyshev_order = 1;
  sparse_shape.layer_widths = {1};
  ChebGcnConfig crowded_shape;  // another K and widths: allowed
  const ChebGcn sparse(sparse_shape, 3);
  const ChebGcn crowded(crowded_shape, 4);
  save_switched_model(dir / "switch.json", SwitchedModel{sparse, crowded, 0.08});
  EXPECT_TRUE(std::holds_alternative<SwitchedModel>(load_any_model(dir / "switch.json")));
  // A switched model has no one shape to check against the options.
  EXPECT_THAT([&] { load_any_model(dir / "switch.json", sparse_shape); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("switch.json: a switched model (two networks), expected one network")));
  const SwitchedModel loaded = load_switched_model(dir / "switch.json");
  EXPECT_EQ(loaded.threshold, 0.08);
  EXPECT_EQ(loaded.sparse.config(), sparse_shape);
  EXPECT_EQ(loaded.crowded.config(), crowded_shape);
  EXPECT_TRUE(std::equal(sparse.parameters().begin(), sparse.parameters().end(),
                         loaded.sparse.parameters().begin()));
  EXPECT_TRUE(std::equal(crowded.parameters().begin(), crowded.parameters().end(),
                         loaded.crowded.parameters().begin()));
  EXPECT_THAT(load_error(dir / "switch.json"),
              ::testing::AllOf(HasSubstr("switch.json: a switched model"),
                               HasSubstr("expected one network")));
  save_model(dir / "one.json", sparse);
  EXPECT_TRUE(std::holds_alternative<ChebGcn>(load_any_model(dir / "one.json", sparse_shape)));
  EXPECT_THAT([&] { load_switched_model(dir / "one.json"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("expected 'magex-chebgcn-switch'")));
  ChebGcnConfig other = crowded_shape;
  other.feature_set = "paper+distance";
  other.input_features = 5;
  EXPECT_THAT(
      [&] {
        save_switched_model(dir / "bad.json", {sparse, ChebGcn(other, 5), 0.08});
      },
      ::testing::ThrowsMessage<InputError>(
          ::testing::AllOf(HasSubstr("bad.json"), HasSubstr("differ in feature set"))));
  ChebGcnConfig team = crowded_shape;
  team.decision = kTeamDecision;
  EXPECT_THAT(
      [&] {
        save_switched_model(dir / "bad.json", {sparse, ChebGcn(team, 5), 0.08});
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("differ in decision rule")));
  EXPECT_THAT(
      [&] {
        save_switched_model(dir / "bad.json", {sparse, crowded, 0.0});
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("switch threshold 0")));
  const std::string text = read_file(dir / "switch.json");
  const auto tampered = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    if (at == std::string::npos)
      return "'" + from + "' is not in the file";
    t.replace(at, from.size(), to);
    write_file_atomic(dir / "tampered.json", t);
    try {
      load_switched_model(dir / "tampered.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(tampered("\"agents_per_node\"", "\"agents\""), HasSubstr("switch 'agents'"));
  EXPECT_THAT(tampered("\"threshold\":0.08", "\"threshold\":-1"), HasSubstr("switch threshold"));
  EXPECT_THAT(tampered("\"crowded\":", "\"crowdy\":"), HasSubstr("missing field 'crowded'"));
  EXPECT_THAT(tampered("\"parameter_count\":7", "\"parameter_count\":8"),
              HasSubstr("(\"sparse\")"));
}

}  // namespace
}  // namespace magex::learn

namespace magex::learn {
namespace {

TEST(ModelFile, InputPriorRoundTripsAndAMismatchIsOneClearError) {
  const auto dir = magex::testing::make_temp_dir("learn_model_prior");
  ChebGcnConfig config;
  config.feature_set = "paper+territory";
  config.input_features = 6;
  config.input_prior = distance_prior(FeatureSet::kPaperTerritory, 1.0);
  ASSERT_EQ(config.input_prior.size(), 6u);
  EXPECT_FLOAT_EQ(config.input_prior[4], -10.0f);
  save_model(dir / "model.json", ChebGcn(config, 7));
  EXPECT_EQ(load_model(dir / "model.json", config).config(), config);
  ChebGcnConfig none = config;
  none.input_prior.clear();
  try {
    load_model(dir / "model.json", none);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("built with input prior [0.0,0.0,0.0,0.0,-10.0,0.0]"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("the options ask for none"));
  }
  EXPECT_THROW(distance_prior(FeatureSet::kPaper, 1.0), ConfigError);
  EXPECT_THROW(distance_prior(FeatureSet::kPaperTerritory, -1.0), ConfigError);
  EXPECT_TRUE(distance_prior(FeatureSet::kPaper, 0.0).empty());
}

TEST(ModelFile, DecisionRuleRoundTripsAndAMismatchIsOneClearError) {
  const auto dir = magex::testing::make_temp_dir("learn_model_decision");
  ChebGcnConfig sequential;
  save_model(dir / "sequential.json", ChebGcn(sequential, 3));
  // The paper's rule is the default and is not written, so older files read the same.
  EXPECT_EQ(read_file(dir / "sequential.json").find("decision"), std::string::npos);
  ChebGcnConfig team = sequential;
  team.decision = kTeamDecision;
  save_model(dir / "team.json", ChebGcn(team, 3));
  EXPECT_NE(read_file(dir / "team.json").find("\"decision\":\"team\""), std::string::npos);
  EXPECT_EQ(load_model(dir / "team.json").config().decision, kTeamDecision);
  EXPECT_EQ(load_model(dir / "team.json", team).config(), team);
  EXPECT_THAT([&] { load_model(dir / "team.json", sequential); },
              ::testing::ThrowsMessage<InputError>(::testing::AllOf(
                  HasSubstr("team.json"), HasSubstr("built for decision rule 'team'"),
                  HasSubstr("ask for 'sequential'"))));
  std::string text = read_file(dir / "team.json");
  text.replace(text.find("\"team\""), 6, "\"tean\"");
  write_file_atomic(dir / "odd.json", text);
  EXPECT_THAT([&] { load_model(dir / "odd.json"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("'sequential', 'joint' or 'team'")));
}

TEST(ModelFile, StateValueRoundTripsAndAMismatchIsOneClearError) {
  const auto dir = magex::testing::make_temp_dir("learn_model_value");
  ChebGcnConfig plain;
  save_model(dir / "plain.json", ChebGcn(plain, 3));
  // Off by default and then not written, so older files read the same.
  EXPECT_EQ(read_file(dir / "plain.json").find("state_value"), std::string::npos);
  ChebGcnConfig valued = plain;
  valued.state_value = true;
  ChebGcn net(valued, 3);
  for (std::size_t i = net.parameter_count() - 4; i < net.parameter_count(); ++i)
    net.parameters()[i] = 0.25f * static_cast<float>(i % 7);
  save_model(dir / "valued.json", net);
  const ChebGcn loaded = load_model(dir / "valued.json", valued);
  EXPECT_EQ(loaded.config(), valued);
  const FeatureMatrix x = testing::random_features(5, 4, 8);
  EXPECT_FLOAT_EQ(loaded.state_value(x), net.state_value(x));
  EXPECT_NE(net.state_value(x), 0.0f);
  EXPECT_THAT([&] { load_model(dir / "valued.json", plain); },
              ::testing::ThrowsMessage<InputError>(::testing::AllOf(
                  HasSubstr("valued.json"), HasSubstr("built with a state value"),
                  HasSubstr("without one (--state-value)"))));
  EXPECT_THAT([&] { load_model(dir / "plain.json", valued); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("built without a state value")));
  std::string text = read_file(dir / "valued.json");
  text.replace(text.find("\"state_value\":true"), 18, "\"state_value\":1");
  write_file_atomic(dir / "odd.json", text);
  EXPECT_THAT([&] { load_model(dir / "odd.json"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("'state_value' has the wrong type")));
}

TEST(ModelFile, TargetSemanticsRoundTripAndAMismatchIsOneClearError) {
  const auto dir = magex::testing::make_temp_dir("learn_model_semantics");
  ChebGcnConfig centre;
  save_model(dir / "centre.json", ChebGcn(centre, 3));
  // The paper's semantics is the default and is not written, so older files read the same.
  EXPECT_EQ(read_file(dir / "centre.json").find("graph_"), std::string::npos);
  ChebGcnConfig frontier = centre;
  frontier.graph_target = "frontier";
  frontier.graph_redecide = "explored";
  save_model(dir / "frontier.json", ChebGcn(frontier, 3));
  const std::string text = read_file(dir / "frontier.json");
  EXPECT_NE(text.find("\"graph_redecide\":\"explored\",\"graph_target\":\"frontier\""),
            std::string::npos);
  EXPECT_EQ(load_model(dir / "frontier.json").config(), frontier);
  EXPECT_EQ(load_model(dir / "centre.json").config().graph_target, "centre");
  EXPECT_THAT([&] { load_model(dir / "frontier.json", centre); },
              ::testing::ThrowsMessage<InputError>(::testing::AllOf(
                  HasSubstr("frontier.json"),
                  HasSubstr("trained under --graph-target frontier --graph-redecide explored, the "
                            "options ask for --graph-target centre"))));
  std::string odd = text;
  odd.replace(odd.find("\"frontier\""), 10, "\"frontear\"");
  write_file_atomic(dir / "odd.json", odd);
  EXPECT_THAT(
      [&] { load_model(dir / "odd.json"); },
      ::testing::ThrowsMessage<InputError>(HasSubstr("must be 'centre', 'frontier' or 'view'")));
  // Halves of a switched model trained under different semantics are refused.
  SwitchedModel two{ChebGcn(centre, 1), ChebGcn(frontier, 2), 0.2};
  EXPECT_THAT([&] { save_switched_model(dir / "switch.json", two); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("differ in graph target")));
}

}  // namespace
}  // namespace magex::learn
