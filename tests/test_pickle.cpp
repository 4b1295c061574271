#include <catch2/catch.hpp>

#include <cstring>
#include <string>
#include <vector>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/pickle.h"

using namespace voxscene;

namespace {

const std::filesystem::path kPickle = std::filesystem::path(VOXSCENE_SOURCE_DIR) / "tests/data/upstream/midiffusion_results.pkl";

std::string bytes(std::initializer_list<int> b) {
  std::string s;
  for (int x : b) s += static_cast<char>(x);
  return s;
}

}  // namespace

// Byte streams written by hand from the pickle opcodes (Lib/pickletools.py).
TEST_CASE("pickle: values of protocol 4, the memo shared", "[pickle]") {
  // {"a": [1, -2, 300, 2.5, True, None], "b": ("x", b"yz"), "c": <memo 1: the same list>}
  std::string p = bytes({0x80, 4, '}', 0x94, '(', 0x8c, 1, 'a', ']', 0x94, '(', 'K', 1, 'J'});
  p += bytes({0xfe, 0xff, 0xff, 0xff, 'M', 0x2c, 0x01, 'G', 0x40, 0x04, 0, 0, 0, 0, 0, 0, 0x88, 'N', 'e'});
  p += bytes({0x8c, 1, 'b', 0x8c, 1, 'x', 'C', 2, 'y', 'z', 0x86, 0x8c, 1, 'c', 'h', 1, 'u', '.'});
  const Pickle doc = parsePickle(p, "hand");
  const PyValue* v = doc.root;
  REQUIRE(v->kind == PyValue::kDict);
  const PyValue* a = v->get("a");
  REQUIRE(a);
  REQUIRE(a->kind == PyValue::kList);
  REQUIRE(a->items.size() == 6);
  CHECK(a->items[0]->i == 1);
  CHECK(a->items[1]->i == -2);
  CHECK(a->items[2]->i == 300);
  CHECK(a->items[3]->f == 2.5);
  CHECK(a->items[4]->b);
  CHECK(a->items[5]->kind == PyValue::kNone);
  const PyValue* b = v->get("b");
  REQUIRE(b->kind == PyValue::kTuple);
  CHECK(b->items[0]->s == "x");
  CHECK(b->items[1]->kind == PyValue::kBytes);
  CHECK(b->items[1]->s == "yz");
  CHECK(v->get("c") == a);  // one list, referred to twice
  CHECK(v->get("missing") == nullptr);
}

TEST_CASE("pickle: classes are recorded, never run, numpy arrays decoded", "[pickle]") {
  const Pickle doc = parsePickle(readFileBytes(kPickle), kPickle.string());
  const PyValue* r = doc.root;
  REQUIRE(r->kind == PyValue::kObject);
  CHECK(r->s == "threed_front.evaluation.ThreedFrontResults");
  const PyValue* layouts = r->attr("_predicted_layouts");
  REQUIRE(layouts);
  REQUIRE(layouts->items.size() == 3);
  const NdArray t = numpyArray(*layouts->items[0]->get("translations"), "t");
  CHECK(t.shape == std::vector<std::size_t>{3, 3});
  CHECK(t.num[0] == Approx(0.1));
  CHECK(t.num[8] == Approx(1.3));
  const NdArray empty = numpyArray(*layouts->items[2]->get("sizes"), "s");
  CHECK(empty.count() == 0);
  const PyValue* test = r->attr("_test_dataset");
  REQUIRE(test);
  CHECK(test->s == "threed_front.datasets.threed_front.CachedThreedFront");
  CHECK(test->attr("_object_types")->items.size() == 21);
  // Plain numbers and lists convert too; other values name the place.
  CHECK(numpyArray(*r->attr("_scene_indices"), "i").num == std::vector<double>{1, 0, 1});
  CHECK_THROWS_WITH(numpyArray(*test->attr("_base_dir"), "base"), Catch::Contains("base: expected numbers, got a str"));
}

TEST_CASE("pickle: malformed streams name the byte", "[pickle]") {
  const std::string good = readFileBytes(kPickle);
  // Truncated anywhere: an error, never a crash or a partial value.
  for (std::size_t cut : {std::size_t(1), std::size_t(11), good.size() / 3, good.size() / 2, good.size() - 1})
    CHECK_THROWS_AS(parsePickle(good.substr(0, cut), "cut"), FormatError);
  CHECK_THROWS_WITH(parsePickle(good.substr(0, 30), "cut"), Catch::Contains("cut: pickle byte") && Catch::Contains("truncated"));
  // Protocol 0 (text opcodes), a persistent id (torch.save), a memo never stored, underflow.
  CHECK_THROWS_WITH(parsePickle("(lp0\nI1\na.", "text"), Catch::Contains("protocol 2 or later"));
  CHECK_THROWS_WITH(parsePickle(bytes({0x80, 2, 'N', 'Q', '.'}), "torch"), Catch::Contains("persistent id"));
  CHECK_THROWS_WITH(parsePickle(bytes({0x80, 4, 'h', 7, '.'}), "memo"), Catch::Contains("memo entry 7"));
  CHECK_THROWS_WITH(parsePickle(bytes({0x80, 4, 'a', '.'}), "under"), Catch::Contains("pickle byte 2: stack underflow"));
  CHECK_THROWS_WITH(parsePickle(bytes({0x80, 9, 'N', '.'}), "proto"), Catch::Contains("protocol 9"));
  // A list that holds itself: read (no leak), but no array.
  const Pickle self = parsePickle(bytes({0x80, 4, ']', 0x94, 'h', 0, 'a', '.'}), "self");
  REQUIRE(self.root->items.size() == 1);
  CHECK(self.root->items[0] == self.root);
  CHECK_THROWS_WITH(numpyArray(*self.root, "self"), Catch::Contains("nested more than 32 deep"));
  // A bound on the values a stream may make.
  CHECK_THROWS_WITH(parsePickle(good, "bomb", 100), Catch::Contains("more than 100 values"));
}

// Protocol 2 (Python 3's pickle.dump(..., protocol=2)) has no bytes opcode: a numpy
// array's data is _codecs.encode(text, 'latin1'). Written by hand from what numpy 1.26
// writes for np.array([1, 2], dtype='<f4'), memo puts left out.
TEST_CASE("pickle: a protocol-2 numpy array, its data as latin1 text", "[pickle]") {
  std::string p = bytes({0x80, 2});
  p += "cnumpy.core.multiarray\n_reconstruct\ncnumpy\nndarray\nK" + bytes({0, 0x85});
  p += "c_codecs\nencode\nX" + bytes({1, 0, 0, 0}) + "bX" + bytes({6, 0, 0, 0}) + "latin1" + bytes({0x86, 'R'});
  p += bytes({0x87, 'R'});
  p += "(K" + bytes({1, 'K', 2, 0x85}) + "cnumpy\ndtype\nX" + bytes({2, 0, 0, 0}) + "f4" + bytes({0x89, 0x88, 0x87, 'R'});
  p += "(K" + bytes({3}) + "X" + bytes({1, 0, 0, 0}) + "<NNNJ" + bytes({0xff, 0xff, 0xff, 0xff}) + "J" +
       bytes({0xff, 0xff, 0xff, 0xff}) + "K" + bytes({0, 't', 'b', 0x89});
  // float32 1 and 2 (00 00 80 3f, 00 00 00 40) as latin1 code points in UTF-8: 0x80 -> c2 80.
  p += "c_codecs\nencode\nX" + bytes({9, 0, 0, 0}) + bytes({0, 0, 0xc2, 0x80, 0x3f, 0, 0, 0, 0x40});
  p += "X" + bytes({6, 0, 0, 0}) + "latin1" + bytes({0x86, 'R', 't', 'b', '.'});
  const Pickle doc = parsePickle(p, "protocol2");
  const NdArray a = numpyArray(*doc.root, "protocol2");
  REQUIRE(a.shape == std::vector<std::size_t>{2});
  CHECK(a.num == std::vector<double>{1.0, 2.0});
  // Text beyond latin1 is no byte string.
  std::string bad = bytes({0x80, 2}) + "c_codecs\nencode\nX" + bytes({3, 0, 0, 0}) + "\xe2\x82\xac" + "X" +
                    bytes({6, 0, 0, 0}) + "latin1" + bytes({0x86, 'R', '.'});
  CHECK_THROWS_WITH(parsePickle(bad, "euro"), Catch::Contains("beyond latin1"));
}
