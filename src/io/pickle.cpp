#include "voxscene/io/pickle.h"

#include <cstring>
#include <unordered_map>

#include "voxscene/error.h"
#include "voxscene/util/limits.h"

namespace voxscene {

namespace {

class Unpickler {
 public:
  Unpickler(const std::string& bytes, const std::string& where, std::size_t max_values, std::deque<PyValue>& values)
      : p_(reinterpret_cast<const unsigned char*>(bytes.data())),
        n_(bytes.size()),
        where_(where),
        max_(max_values),
        values_(values) {}

  PyRef run() {
    while (true) {
      op_at_ = pos_;
      const unsigned char op = take(1)[0];
      switch (op) {
        case 0x80: {  // PROTO
          const int proto = take(1)[0];
          if (proto < 2 || proto > 5) fail("protocol " + std::to_string(proto) + " (2 to 5 are read)");
          break;
        }
        case 0x95:  // FRAME: a length, then the frame's opcodes inline
          take(8);
          break;
        case '.':  // STOP
          if (stack_.empty()) fail("STOP with an empty stack");
          return stack_.back();
        case '(':
          marks_.push_back(stack_.size());
          break;
        case '0':  // POP
          if (!marks_.empty() && marks_.back() == stack_.size()) {
            marks_.pop_back();
          } else {
            pop();
          }
          break;
        case '1':  // POP_MARK
          popMark();
          break;
        case '2':  // DUP
          push(top());
          break;
        default: {
          if (scalarOp(op) || collectionOp(op) || objectOp(op)) break;
          char hex[8];
          std::snprintf(hex, sizeof hex, "0x%02x", op);
          fail(std::string("opcode ") + hex +
               " is not read (text protocols 0 and 1, extension codes): save with protocol 2 or later");
        }
      }
    }
  }

 private:
  // Opcodes that push a scalar: None, bools, ints, floats, strings, bytes. False for others.
  bool scalarOp(unsigned char op) {
    switch (op) {
      case 'N':
        push(make(PyValue::kNone));
        break;
      case 0x88:
      case 0x89: {
        auto v = make(PyValue::kBool);
        v->b = op == 0x88;
        push(v);
        break;
      }
      case 'J':
        pushInt(static_cast<std::int32_t>(le(take(4), 4)));
        break;
      case 'K':
        pushInt(take(1)[0]);
        break;
      case 'M':
        pushInt(static_cast<std::int64_t>(le(take(2), 2)));
        break;
      case 0x8a:  // LONG1
      case 0x8b: {  // LONG4
        const std::uint64_t len = op == 0x8a ? take(1)[0] : le(take(4), 4);
        if (len > 8) fail("an integer of " + std::to_string(len) + " bytes (at most 8 are read)");
        const unsigned char* d = take(static_cast<std::size_t>(len));
        std::uint64_t u = le(d, static_cast<int>(len));
        if (len > 0 && len < 8 && (d[len - 1] & 0x80)) u |= ~std::uint64_t(0) << (8 * len);  // sign-extend
        std::int64_t x;
        std::memcpy(&x, &u, sizeof x);
        pushInt(x);
        break;
      }
      case 'G': {  // BINFLOAT, big-endian
        const unsigned char* d = take(8);
        std::uint64_t u = 0;
        for (int k = 0; k < 8; ++k) u = (u << 8) | d[k];
        auto v = make(PyValue::kFloat);
        std::memcpy(&v->f, &u, sizeof v->f);
        push(v);
        break;
      }
      case 0x8c:
        pushText(PyValue::kStr, take(1)[0]);
        break;
      case 'X':
        pushText(PyValue::kStr, le(take(4), 4));
        break;
      case 0x8d:
        pushText(PyValue::kStr, le(take(8), 8));
        break;
      case 'C':
      case 'U':  // SHORT_BINSTRING (Python 2 str): bytes
        pushText(PyValue::kBytes, take(1)[0]);
        break;
      case 'B':
      case 'T':
        pushText(PyValue::kBytes, le(take(4), 4));
        break;
      case 0x8e:
      case 0x96:  // BYTEARRAY8
        pushText(PyValue::kBytes, le(take(8), 8));
        break;
      default:
        return false;
    }
    return true;
  }

  // Opcodes that make or fill a list, tuple, set or dict. False for others.
  bool collectionOp(unsigned char op) {
    switch (op) {
      case ']':
        push(make(PyValue::kList));
        break;
      case ')':
        push(make(PyValue::kTuple));
        break;
      case '}':
        push(make(PyValue::kDict));
        break;
      case 0x8f:
        push(make(PyValue::kSet));
        break;
      case 'l':
      case 't':
      case 0x91: {  // LIST, TUPLE, FROZENSET: from the mark
        auto v = make(op == 'l' ? PyValue::kList : op == 't' ? PyValue::kTuple : PyValue::kSet);
        v->items = popMark();
        push(v);
        break;
      }
      case 0x85:
      case 0x86:
      case 0x87: {  // TUPLE1..3
        const std::size_t k = op - 0x84;
        if (stack_.size() < k + floor()) fail("stack underflow");
        auto v = make(PyValue::kTuple);
        v->items.assign(stack_.end() - static_cast<std::ptrdiff_t>(k), stack_.end());
        stack_.resize(stack_.size() - k);
        push(v);
        break;
      }
      case 'a': {  // APPEND
        PyRef x = pop();
        container(PyValue::kList).items.push_back(x);
        break;
      }
      case 'e':  // APPENDS
      case 0x90: {  // ADDITEMS
        std::vector<PyRef> xs = popMark();
        PyValue& c = container(op == 'e' ? PyValue::kList : PyValue::kSet);
        c.items.insert(c.items.end(), xs.begin(), xs.end());
        break;
      }
      case 'd': {  // DICT from the mark
        std::vector<PyRef> xs = popMark();
        auto v = make(PyValue::kDict);
        setItems(*v, xs);
        push(v);
        break;
      }
      case 's': {  // SETITEM
        PyRef value = pop(), key = pop();
        container(PyValue::kDict).dict.emplace_back(key, value);
        break;
      }
      case 'u': {  // SETITEMS
        std::vector<PyRef> xs = popMark();
        setItems(container(PyValue::kDict), xs);
        break;
      }
      default:
        return false;
    }
    return true;
  }

  // Opcodes of globals, objects (REDUCE, NEWOBJ, BUILD) and the memo; the refused ones
  // (persistent ids, out-of-band buffers) fail. False for others.
  bool objectOp(unsigned char op) {
    switch (op) {
      case 'c': {  // GLOBAL "module\nname\n"
        const std::string module = line(), name = line();
        pushGlobal(module, name);
        break;
      }
      case 0x93: {  // STACK_GLOBAL
        PyRef name = pop(), module = pop();
        if (module->kind != PyValue::kStr || name->kind != PyValue::kStr) fail("STACK_GLOBAL of non-strings");
        pushGlobal(module->s, name->s);
        break;
      }
      case 'R':     // REDUCE: callable(*args)
      case 0x81: {  // NEWOBJ: cls.__new__(cls, *args)
        PyRef args = pop(), callable = pop();
        push(object(*callable, *args));
        break;
      }
      case 0x92: {  // NEWOBJ_EX: cls, args, kwargs
        pop();  // kwargs (ignored)
        PyRef args = pop(), cls = pop();
        push(object(*cls, *args));
        break;
      }
      case 'b': {  // BUILD: obj.__setstate__(state)
        PyRef state = pop();
        PyValue& obj = *top();
        if (obj.kind != PyValue::kObject) fail(std::string("BUILD on a ") + obj.kindName());
        obj.state = state;
        break;
      }
      case 0x94:  // MEMOIZE
        memo_[static_cast<std::uint32_t>(memo_.size())] = top();
        break;
      case 'q':
        memo_[take(1)[0]] = top();
        break;
      case 'r':
        memo_[static_cast<std::uint32_t>(le(take(4), 4))] = top();
        break;
      case 'h':
        get(take(1)[0]);
        break;
      case 'j':
        get(static_cast<std::uint32_t>(le(take(4), 4)));
        break;
      case 'P':
      case 'Q':
        fail("a persistent id (objects pickled by reference, e.g. torch tensors) cannot be read");
      case 0x97:
      case 0x98:
        fail("an out-of-band buffer (protocol 5 with buffer_callback) cannot be read");
      default:
        return false;
    }
    return true;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw FormatError(where_ + ": pickle byte " + std::to_string(op_at_) + ": " + what);
  }
  const unsigned char* take(std::size_t k) {
    if (k > n_ - pos_) fail("truncated (the stream ends inside an opcode)");
    const unsigned char* d = p_ + pos_;
    pos_ += k;
    return d;
  }
  static std::uint64_t le(const unsigned char* d, int k) {
    std::uint64_t u = 0;
    for (int i = k - 1; i >= 0; --i) u = (u << 8) | d[i];
    return u;
  }
  std::string line() {
    const std::size_t start = pos_;
    while (pos_ < n_ && p_[pos_] != '\n') ++pos_;
    if (pos_ >= n_) fail("truncated GLOBAL");
    return std::string(reinterpret_cast<const char*>(p_ + start), pos_++ - start);
  }
  std::size_t floor() const { return marks_.empty() ? 0 : marks_.back(); }
  PyRef make(PyValue::Kind k) {
    if (values_.size() >= max_) fail("more than " + std::to_string(max_) + " values");
    values_.emplace_back();
    values_.back().kind = k;
    return &values_.back();
  }
  void push(PyRef v) {
    if (stack_.size() >= max_) fail("more than " + std::to_string(max_) + " values");
    stack_.push_back(v);
  }
  PyRef pop() {
    if (stack_.size() <= floor()) fail("stack underflow");
    PyRef v = stack_.back();
    stack_.pop_back();
    return v;
  }
  const PyRef& top() const {
    if (stack_.size() <= floor()) fail("stack underflow");
    return stack_.back();
  }
  std::vector<PyRef> popMark() {
    if (marks_.empty()) fail("no MARK");
    const std::size_t m = marks_.back();
    marks_.pop_back();
    std::vector<PyRef> out(stack_.begin() + static_cast<std::ptrdiff_t>(m), stack_.end());
    stack_.resize(m);
    return out;
  }
  PyValue& container(PyValue::Kind k) {
    PyValue& c = *top();
    if (c.kind != k) fail(std::string("adding items to a ") + c.kindName());
    return c;
  }
  void setItems(PyValue& d, const std::vector<PyRef>& xs) {
    if (xs.size() % 2) fail("an odd number of dict items");
    for (std::size_t k = 0; k < xs.size(); k += 2) d.dict.emplace_back(xs[k], xs[k + 1]);
  }
  void pushInt(std::int64_t x) {
    auto v = make(PyValue::kInt);
    v->i = x;
    push(v);
  }
  void pushText(PyValue::Kind k, std::uint64_t len) {
    if (len > n_ - pos_) fail("truncated (a string of " + std::to_string(len) + " bytes)");
    auto v = make(k);
    v->s.assign(reinterpret_cast<const char*>(take(static_cast<std::size_t>(len))), static_cast<std::size_t>(len));
    push(v);
  }
  void pushGlobal(const std::string& module, const std::string& name) {
    auto v = make(PyValue::kGlobal);
    v->s = module + "." + name;
    push(v);
  }
  PyRef object(const PyValue& callable, const PyValue& args) {
    if (args.kind != PyValue::kTuple) fail("a call whose arguments are not a tuple");
    if (callable.kind == PyValue::kGlobal && callable.s == "_codecs.encode") return latin1Bytes(args);
    auto v = make(PyValue::kObject);
    v->s = callable.kind == PyValue::kGlobal ? callable.s : std::string("<") + callable.kindName() + ">";
    v->items = args.items;
    return v;
  }
  // Protocol 2 has no bytes type: Python 3 pickles bytes (a numpy array's data among
  // them) as _codecs.encode(text, 'latin1'), each byte one code point of the text.
  PyRef latin1Bytes(const PyValue& args) {
    if (args.items.size() != 2 || args.items[0]->kind != PyValue::kStr || args.items[1]->kind != PyValue::kStr ||
        (args.items[1]->s != "latin1" && args.items[1]->s != "latin-1"))
      fail("_codecs.encode other than of text to latin1 (protocol 2's bytes)");
    const std::string& utf8 = args.items[0]->s;
    auto v = make(PyValue::kBytes);
    v->s.reserve(utf8.size());
    for (std::size_t i = 0; i < utf8.size(); ++i) {
      const auto c = static_cast<unsigned char>(utf8[i]);
      if (c < 0x80) {
        v->s += static_cast<char>(c);
      } else if ((c == 0xc2 || c == 0xc3) && i + 1 < utf8.size()) {  // U+0080..U+00FF
        v->s += static_cast<char>(((c & 0x03) << 6) | (static_cast<unsigned char>(utf8[++i]) & 0x3f));
      } else {
        fail("_codecs.encode of text beyond latin1");
      }
    }
    return v;
  }
  void get(std::uint32_t k) {
    auto it = memo_.find(k);
    if (it == memo_.end()) fail("memo entry " + std::to_string(k) + " was never stored");
    push(it->second);
  }

  const unsigned char* p_;
  std::size_t n_, pos_ = 0, op_at_ = 0;
  const std::string& where_;
  std::size_t max_;
  std::deque<PyValue>& values_;
  std::vector<PyRef> stack_;
  std::vector<std::size_t> marks_;
  std::unordered_map<std::uint32_t, PyRef> memo_;
};

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// numpy.dtype('f4', False, True) with state (3, '<', ...): the descr "<f4".
std::string dtypeDescr(const PyValue& d, const std::string& where) {
  if (d.kind != PyValue::kObject || !endsWith(d.s, "numpy.dtype") || d.items.empty() ||
      d.items[0]->kind != PyValue::kStr)
    throw FormatError(where + ": expected a numpy dtype, got a " + d.kindName() + " " + d.s);
  std::string order = "|";
  if (d.state && d.state->kind == PyValue::kTuple && d.state->items.size() > 1 &&
      d.state->items[1]->kind == PyValue::kStr)
    order = d.state->items[1]->s;
  if (order == ">") throw FormatError(where + ": big-endian dtype >" + d.items[0]->s + " is not read");
  return order + d.items[0]->s;
}

void flatten(const PyValue& v, std::size_t depth, NdArray& a, const std::string& where) {
  if (v.kind == PyValue::kList || v.kind == PyValue::kTuple) {
    if (depth >= 32) throw FormatError(where + ": lists nested more than 32 deep");
    if (depth == a.shape.size()) {
      // The numbers the shape holds, against the budget before they are gathered: shared
      // references can make a few KB of pickle a list of billions.
      a.shape.push_back(v.items.size());
      double n = 1;
      for (std::size_t d : a.shape) n *= static_cast<double>(d);
      checkMemoryBudget(n * sizeof(double), where + ": nested lists of shape " + a.shapeString());
    } else if (a.shape[depth] != v.items.size()) throw FormatError(where + ": nested lists are not rectangular");
    for (const auto& x : v.items) flatten(*x, depth + 1, a, where);
    return;
  }
  if (depth != a.shape.size()) throw FormatError(where + ": nested lists are not rectangular");
  if (v.kind == PyValue::kInt) a.num.push_back(static_cast<double>(v.i));
  else if (v.kind == PyValue::kFloat) a.num.push_back(v.f);
  else if (v.kind == PyValue::kBool) a.num.push_back(v.b ? 1 : 0);
  else throw FormatError(where + ": expected numbers, got a " + v.kindName());
}

}  // namespace

const PyValue* PyValue::get(const std::string& key) const {
  if (kind != kDict) return nullptr;
  for (const auto& [k, v] : dict)
    if (k->kind == kStr && k->s == key) return v;
  return nullptr;
}

const PyValue* PyValue::attr(const std::string& key) const {
  if (kind != kObject || !state) return nullptr;
  if (state->kind == kDict) return state->get(key);
  // (dict, slots) from objects with __slots__.
  if (state->kind == kTuple)
    for (const auto& part : state->items)
      if (const PyValue* v = part->get(key)) return v;
  return nullptr;
}

const char* PyValue::kindName() const {
  static const char* names[] = {"None", "bool", "int", "float", "str", "bytes", "list", "tuple", "dict", "set", "class", "object"};
  return names[kind];
}

Pickle parsePickle(const std::string& bytes, const std::string& where, std::size_t max_values) {
  Pickle p;
  p.root = Unpickler(bytes, where, max_values, p.values).run();
  return p;
}

NdArray numpyArray(const PyValue& v, const std::string& where) {
  if (v.kind == PyValue::kObject && endsWith(v.s, "multiarray._reconstruct")) {
    const PyValue* st = v.state;
    if (!st || st->kind != PyValue::kTuple || st->items.size() != 5)
      throw FormatError(where + ": a numpy array without its state (version, shape, dtype, fortran, data)");
    const PyValue& shape = *st->items[1];
    if (shape.kind != PyValue::kTuple) throw FormatError(where + ": numpy array shape is not a tuple");
    std::vector<std::size_t> dims;
    for (const auto& d : shape.items) {
      if (d->kind != PyValue::kInt || d->i < 0) throw FormatError(where + ": numpy array shape is not a tuple of sizes");
      dims.push_back(static_cast<std::size_t>(d->i));
    }
    const std::string descr = dtypeDescr(*st->items[2], where);
    const PyValue& fortran = *st->items[3];
    if (fortran.kind == PyValue::kBool && fortran.b && dims.size() > 1)
      throw FormatError(where + ": Fortran-order numpy arrays are not read");
    const PyValue& data = *st->items[4];
    if (data.kind != PyValue::kBytes)
      throw FormatError(where + ": numpy array of dtype " + descr + " holds Python objects, not raw data");
    return decodeNumpyData(descr, dims, reinterpret_cast<const unsigned char*>(data.s.data()), data.s.size(), where);
  }
  if (v.kind == PyValue::kObject && endsWith(v.s, "multiarray.scalar") && v.items.size() == 2 &&
      v.items[1]->kind == PyValue::kBytes) {
    const std::string descr = dtypeDescr(*v.items[0], where);
    return decodeNumpyData(descr, {}, reinterpret_cast<const unsigned char*>(v.items[1]->s.data()), v.items[1]->s.size(),
                           where);
  }
  NdArray a;
  flatten(v, 0, a, where);
  return a;
}

}  // namespace voxscene
