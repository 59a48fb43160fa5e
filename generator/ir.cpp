#include "pkmdyn/generator/ir.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

namespace pkmdyn::gen {

using namespace GiNaC;

const char* op_name(op_kind k) {
  switch (k) {
    case op_kind::input: return "input";
    case op_kind::constant: return "constant";
    case op_kind::add: return "add";
    case op_kind::sub: return "sub";
    case op_kind::neg: return "neg";
    case op_kind::mul: return "mul";
    case op_kind::div: return "div";
    case op_kind::sin: return "sin";
    case op_kind::cos: return "cos";
    case op_kind::tan: return "tan";
    case op_kind::sqrt: return "sqrt";
    case op_kind::atan2: return "atan2";
    case op_kind::acos: return "acos";
    case op_kind::asin: return "asin";
  }
  return "?";
}

namespace {


struct node_key {
  op_kind op;
  int a, b, array, slot;
  std::uint64_t bits;
  bool operator==(const node_key& o) const {
    return op == o.op && a == o.a && b == o.b && array == o.array && slot == o.slot && bits == o.bits;
  }
};
struct node_key_hash {
  std::size_t operator()(const node_key& k) const {
    std::size_t h = static_cast<std::size_t>(k.op);
    for (std::uint64_t v : {std::uint64_t(k.a), std::uint64_t(k.b), std::uint64_t(k.array), std::uint64_t(k.slot), k.bits})
      h = h * 1000003u ^ std::hash<std::uint64_t>()(v);
    return h;
  }
};

class lowering {
 public:
  explicit lowering(const program& p) : p_(p) {}

  ir_function run(const std::string& name, const std::string& doc) {
    f_.name = name;
    f_.doc = doc;
    for (std::size_t a = 0; a < p_.inputs().size(); ++a) {
      const auto& in = p_.inputs()[a];
      f_.inputs.push_back({in.name, in.doc, {}, in.symbols.size()});
      for (std::size_t s = 0; s < in.symbols.size(); ++s) {
        atoms_.emplace(in.symbols[s], atom{"i" + std::to_string(a) + "_" + std::to_string(s), -1,
                                            static_cast<int>(a), static_cast<int>(s), false});
      }
    }
    const auto& temps = p_.temporaries();
    for (std::size_t k = 0; k < temps.size(); ++k)
      atoms_.emplace(temps[k].symbol, atom{"", static_cast<int>(k), -1, -1, false});
    // Definitions refer to earlier temporaries only, so in index order no key
    // is computed recursively.
    for (std::size_t k = 0; k < temps.size(); ++k) canon(temps[k].symbol);
    temp_refs_.assign(temps.size(), ir_ref{});
    temp_done_.assign(temps.size(), false);
    for (const auto& t : temps) note_scaled_symbols(t.definition);
    for (const auto& o : p_.outputs())
      for (const ex& v : o.values) note_scaled_symbols(v);
    for (const auto& g : p_.guards()) {
      ir_ref r = convert(g.value);
      if (!g.absolute && r.negated) r = {emit(op_kind::neg, r.node), false};
      const int protects = g.protects.is_zero() ? -1 : convert(g.protects).node;
      const ir_ref scale = g.scale.is_zero() ? ir_ref{} : convert(g.scale);
      f_.guards.push_back({r.node, g.at_least, g.threshold.value, g.status, g.reason, g.absolute, protects,
                           g.threshold.home, g.threshold.amplification, g.threshold.rounding, scale});
    }
    for (const auto& o : p_.outputs()) {
      ir_array arr{o.name, o.doc, {}, o.values.size()};
      for (const ex& v : o.values) arr.values.push_back(convert(v));
      f_.outputs.push_back(arr);
    }
    prune();
    return f_;
  }

 private:
  struct atom {
    std::string key;
    int temp;  // temporary index or -1
    int array, slot;
    bool unused;
  };

  // Canonical structural key with the sign taken out: independent of GiNaC's
  // internal term order, and the same for a - b and b - a (GiNaC writes a sum
  // inside a product either way, by hash order), which differ in `sign` only.
  struct canonical {
    std::string key;
    int sign = 1;
  };
  // Canonical order: by key, then sign (equal keys are equal values).
  static bool before(const canonical& x, const canonical& y) {
    return x.key < y.key || (x.key == y.key && x.sign < y.sign);
  }

  canonical canon(const ex& e) {
    if (is_a<symbol>(e)) {
      auto it = atoms_.find(e);
      if (it == atoms_.end()) throw std::logic_error("lower: unknown symbol " + ex_to<symbol>(e).get_name());
      if (it->second.key.empty()) structural_key(it->second);
      return {it->second.key, 1};
    }
    if (is_a<numeric>(e)) {
      const numeric& n = ex_to<numeric>(e);
      if (!n.is_real()) throw std::logic_error("lower: complex constant");
      const double v = n.to_double();
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", std::fabs(v));
      return {buf, v < 0 ? -1 : 1};
    }
    if (is_a<add>(e)) {
      std::vector<canonical> terms;
      for (std::size_t i = 0; i < e.nops(); ++i) terms.push_back(canon(e.op(i)));
      std::sort(terms.begin(), terms.end(), before);
      // Equal keys are equal values (two temporaries of one definition that
      // GiNaC could not tell apart): x - x drops out, as sum() drops it.
      std::vector<canonical> kept;
      for (const auto& t : terms) {
        if (!kept.empty() && kept.back().key == t.key && kept.back().sign != t.sign) {
          kept.pop_back();
          continue;
        }
        kept.push_back(t);
      }
      terms = std::move(kept);
      // The key-first term sets the sign of the sum.
      const int flip = terms.empty() ? 1 : terms[0].sign;
      std::string k = "+(";
      for (const auto& t : terms) k += (t.sign * flip < 0 ? "-" : "+") + t.key + ",";
      return {k + ")", flip};
    }
    if (is_a<GiNaC::mul>(e)) {
      std::vector<std::string> parts;
      int sign = 1;
      for (std::size_t i = 0; i < e.nops(); ++i) {
        const canonical c = canon(e.op(i));
        sign *= c.sign;
        if (c.key != "1") parts.push_back(c.key);
      }
      // A signed single factor (GiNaC's -1 * x in a sum) has the factor's key,
      // so that a term keys the same whatever its sign.
      if (parts.empty()) return {"1", sign};
      if (parts.size() == 1) return {parts[0], sign};
      std::sort(parts.begin(), parts.end());
      std::string k = "*(";
      for (const auto& part : parts) k += part + ",";
      return {k + ")", sign};
    }
    if (is_a<power>(e)) {
      const canonical b = canon(e.op(0));
      const ex expo = e.op(1);
      if (is_a<numeric>(expo) && ex_to<numeric>(expo).is_integer()) {
        const bool odd = ex_to<numeric>(expo).is_odd();
        return {"^(" + b.key + "," + canon(expo).key + (ex_to<numeric>(expo).is_negative() ? "-" : "") + ")",
                odd ? b.sign : 1};
      }
      return {"^(" + std::string(b.sign < 0 ? "-" : "") + b.key + "," + key(expo) + ")", 1};
    }
    if (is_a<function>(e)) {
      std::string k = ex_to<function>(e).get_name() + "(";
      for (std::size_t i = 0; i < e.nops(); ++i) k += key(e.op(i)) + ",";
      return {k + ")", 1};
    }
    throw std::logic_error("lower: unsupported expression node");
  }

  // Every c x (a number times one symbol) that some expression computes: in
  // c x y the number goes with x where c x is needed anyway.
  void note_scaled_symbols(const ex& e) {
    for (const_preorder_iterator i = e.preorder_begin(); i != e.preorder_end(); ++i)
      if (is_a<GiNaC::mul>(*i) && i->nops() == 2) {
        const ex a = i->op(0), b = i->op(1);
        if (is_a<numeric>(a) && is_a<symbol>(b)) scaled_symbols_.insert(scaled_key(a, b));
        if (is_a<numeric>(b) && is_a<symbol>(a)) scaled_symbols_.insert(scaled_key(b, a));
      }
  }

  std::string scaled_key(const ex& number, const ex& symbol) { return canon(number).key + "|" + canon(symbol).key; }

  // A temporary keys by the structure of its definition, hashed so that keys
  // stay short, and not by its index: the index follows the order in which the
  // derivation created it, which differed between builds (an ASan build wrote
  // other text; docs/derivation.md, "Determinism").
  void structural_key(atom& a) {
    const ex& definition = p_.temporaries()[a.temp].definition;
    const canonical c = canon(definition);
    std::uint64_t h = 14695981039346656037ull;  // FNV-1a
    auto feed = [&h](char ch) { h = (h ^ static_cast<unsigned char>(ch)) * 1099511628211ull; };
    feed(c.sign < 0 ? '-' : '+');
    for (char ch : c.key) feed(ch);
    char buf[32];
    std::snprintf(buf, sizeof buf, "t%016llx", static_cast<unsigned long long>(h));
    a.key = buf;
  }

  // The key with its sign, where the sign cannot be taken out.
  std::string key(const ex& e) {
    const canonical c = canon(e);
    return (c.sign < 0 ? "-" : "") + c.key;
  }

  static double real_value(const ex& e) {
    const ex v = e.evalf();
    if (!is_a<numeric>(v) || !ex_to<numeric>(v).is_real()) throw std::logic_error("lower: non-real constant");
    return ex_to<numeric>(v).to_double();
  }

  static bool has_symbols(const ex& e) {
    for (const_preorder_iterator i = e.preorder_begin(); i != e.preorder_end(); ++i)
      if (is_a<symbol>(*i)) return true;
    return false;
  }

  int emit(op_kind op, int a = -1, int b = -1, double value = 0.0, int array = -1, int slot = -1) {
    if ((op == op_kind::add || op == op_kind::mul) && a > b) std::swap(a, b);
    std::uint64_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    node_key k{op, a, b, array, slot, bits};
    auto it = hash_.find(k);
    if (it != hash_.end()) return it->second;
    f_.nodes.push_back({op, a, b, value, array, slot});
    const int id = static_cast<int>(f_.nodes.size()) - 1;
    hash_.emplace(k, id);
    return id;
  }

  // The node emit would return, or -1 where there is none yet.
  int find(op_kind op, int a, int b) const {
    if ((op == op_kind::add || op == op_kind::mul) && a > b) std::swap(a, b);
    auto it = hash_.find(node_key{op, a, b, -1, -1, 0});
    return it == hash_.end() ? -1 : it->second;
  }

  int materialise(ir_ref r) { return r.negated ? emit(op_kind::neg, r.node) : r.node; }

  ir_ref constant(double v) {
    if (v < 0) return {emit(op_kind::constant, -1, -1, -v), true};
    return {emit(op_kind::constant, -1, -1, v), false};
  }

  ir_ref convert_atom(const ex& e) {
    auto it = atoms_.find(e);
    if (it == atoms_.end()) throw std::logic_error("lower: unknown symbol " + ex_to<symbol>(e).get_name());
    const atom& a = it->second;
    if (a.temp < 0) return {emit(op_kind::input, -1, -1, 0.0, a.array, a.slot), false};
    if (!temp_done_[a.temp]) {
      // Lower the definition on first use, so dead temporaries never appear.
      temp_refs_[a.temp] = convert(p_.temporaries()[a.temp].definition);
      temp_done_[a.temp] = true;
    }
    return temp_refs_[a.temp];
  }

  // A node that already computes the pair (a, b), as a term or a factor of
  // the same sign, or -1: reusing it costs nothing.
  int existing_pair(bool is_sum, const ir_ref& a, const ir_ref& b, bool& negated) const {
    negated = false;
    if (!is_sum) {
      negated = a.negated != b.negated;
      return find(op_kind::mul, a.node, b.node);
    }
    if (a.negated == b.negated) {
      negated = a.negated;
      return find(op_kind::add, a.node, b.node);
    }
    const ir_ref& pos = a.negated ? b : a;
    const ir_ref& neg = a.negated ? a : b;
    return find(op_kind::sub, pos.node, neg.node);
  }

  // Pairs that some earlier expression has already computed are merged first
  // (greedily, in order), so that a sum or product shares what it can
  // whichever order its operands come in.
  void merge_existing(std::vector<ir_ref>& xs, bool is_sum) const {
    bool merged = true;
    while (merged && xs.size() > 2) {
      merged = false;
      for (std::size_t i = 0; i < xs.size() && !merged; ++i)
        for (std::size_t j = i + 1; j < xs.size() && !merged; ++j) {
          bool neg = false;
          const int n = existing_pair(is_sum, xs[i], xs[j], neg);
          if (n < 0) continue;
          xs[i] = {n, neg};
          xs.erase(xs.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
        }
    }
  }

  // Sum of signed terms: positives first, then subtractions.
  ir_ref sum(std::vector<ir_ref> terms) {
    // x - x: two temporaries of one definition lower to one node.
    for (std::size_t i = 0; i < terms.size();) {
      const ir_ref t = terms[i];
      const auto opposite = std::find_if(terms.begin() + static_cast<std::ptrdiff_t>(i) + 1, terms.end(),
                                         [&t](const ir_ref& u) { return u.node == t.node && u.negated != t.negated; });
      if (opposite == terms.end()) {
        ++i;
        continue;
      }
      terms.erase(opposite);
      terms.erase(terms.begin() + static_cast<std::ptrdiff_t>(i));
    }
    merge_existing(terms, true);
    std::stable_partition(terms.begin(), terms.end(), [](const ir_ref& r) { return !r.negated; });
    if (terms.empty()) return constant(0.0);
    ir_ref acc = terms[0];
    for (std::size_t i = 1; i < terms.size(); ++i) {
      const ir_ref& t = terms[i];
      if (!acc.negated)
        acc = {emit(t.negated ? op_kind::sub : op_kind::add, acc.node, t.node), false};
      else  // every remaining term is negative: -(a) - b = -(a + b)
        acc = {emit(op_kind::add, acc.node, t.node), true};
    }
    return acc;
  }

  ir_ref product(std::vector<ir_ref> factors) {
    merge_existing(factors, false);
    bool neg = false;
    int acc = -1;
    for (const auto& f : factors) {
      neg ^= f.negated;
      acc = acc < 0 ? f.node : emit(op_kind::mul, acc, f.node);
    }
    return {acc, neg};
  }

  // Operands by canonical key, then sign: equal keys are equal values, so
  // what remains of GiNaC's order among them changes nothing.
  std::vector<ex> sorted_operands(const ex& e) {
    std::vector<std::pair<canonical, ex>> ops;
    for (std::size_t i = 0; i < e.nops(); ++i) ops.emplace_back(canon(e.op(i)), e.op(i));
    std::stable_sort(ops.begin(), ops.end(), [](const auto& x, const auto& y) { return before(x.first, y.first); });
    std::vector<ex> r;
    for (auto& o : ops) r.push_back(o.second);
    return r;
  }

  // A sum as written, or, as a factor of a product (where GiNaC writes
  // c (a - b) or -c (b - a) by hash order), with its canonical sign (see canon)
  // and negated back.
  ir_ref convert_sum(const ex& e, bool canonical_sign) {
    const bool flip = canonical_sign && canon(e).sign < 0;
      std::vector<ir_ref> terms;
      double c = 0.0;
      for (const ex& t : sorted_operands(e)) {
        if (!has_symbols(t)) {
          c += real_value(t);
          continue;
        }
        ir_ref r = convert(t);
        r.negated ^= flip;
        terms.push_back(r);
      }
      if (c != 0.0) terms.push_back(constant(flip ? -c : c));
      ir_ref r = sum(terms);
      r.negated ^= flip;
      return r;
  }

  ir_ref convert(const ex& e) {
    if (is_a<numeric>(e)) {
      const numeric& n = ex_to<numeric>(e);
      if (!n.is_real()) throw std::logic_error("lower: complex constant");
      return constant(n.to_double());
    }
    if (is_a<symbol>(e)) return convert_atom(e);
    if (!has_symbols(e)) {
      const ex v = e.evalf();
      if (!is_a<numeric>(v) || !ex_to<numeric>(v).is_real()) throw std::logic_error("lower: non-real constant");
      return constant(ex_to<numeric>(v).to_double());
    }
    if (is_a<add>(e)) return convert_sum(e, false);

    if (is_a<GiNaC::mul>(e)) {
      double c = 1.0;
      std::vector<ir_ref> num, den;
      std::vector<ex> num_symbols;  // the factor where it is a symbol, else 0
      for (const ex& f : sorted_operands(e)) {
        if (!has_symbols(f)) {
          c *= real_value(f);
          continue;
        }
        if (is_a<power>(f) && is_a<numeric>(f.op(1)) && ex_to<numeric>(f.op(1)).is_negative()) {
          den.push_back(convert(pow(f.op(0), -f.op(1))));
          continue;
        }
        num.push_back(is_a<add>(f) ? convert_sum(f, true) : convert(f));
        num_symbols.push_back(is_a<symbol>(f) ? f : ex(0));
      }
      bool neg = c < 0;
      c = std::fabs(c);
      if (c != 1.0) {
        const ir_ref k = constant(c);
        // c x y: where c x is already a node (a scaled column read by several
        // consumers), (c x) y reuses it.
        bool folded = false;
        for (std::size_t i = 0; i < num.size() && !folded && num.size() > 1; ++i)
          if (const int n = find(op_kind::mul, k.node, num[i].node); n >= 0) {
            num[i] = {n, num[i].negated};
            folded = true;
          }
        for (std::size_t i = 0; i < num.size() && !folded && num.size() > 1; ++i)
          if (!num_symbols[i].is_zero() && scaled_symbols_.count(scaled_key(numeric(c), num_symbols[i]))) {
            num[i] = {emit(op_kind::mul, k.node, num[i].node), num[i].negated};
            folded = true;
          }
        if (!folded) num.insert(num.begin(), k);
      }
      ir_ref r = num.empty() ? constant(1.0) : product(num);
      if (!den.empty()) {
        ir_ref d = product(den);
        r = {emit(op_kind::div, r.node, d.node), r.negated != d.negated};
      }
      r.negated ^= neg;
      return r;
    }
    if (is_a<power>(e)) {
      const ex base = e.op(0), expo = e.op(1);
      if (!is_a<numeric>(expo)) throw std::logic_error("lower: symbolic exponent is not supported");
      const numeric n = ex_to<numeric>(expo);
      if (n.is_integer()) {
        long k = n.to_long();
        if (k < 0) {
          ir_ref d = convert(pow(base, -k));
          return {emit(op_kind::div, constant(1.0).node, d.node), d.negated};
        }
        ir_ref b = convert(base);
        std::vector<ir_ref> f(static_cast<std::size_t>(k), b);
        return product(f);
      }
      if (n == numeric(1, 2)) return {emit(op_kind::sqrt, materialise(convert(base))), false};
      if (n == numeric(-1, 2)) {
        int s = emit(op_kind::sqrt, materialise(convert(base)));
        return {emit(op_kind::div, constant(1.0).node, s), false};
      }
      throw std::logic_error("lower: unsupported exponent");
    }
    if (is_a<function>(e)) {
      const std::string fn = ex_to<function>(e).get_name();
      static const std::map<std::string, op_kind> unary = {{"sin", op_kind::sin}, {"cos", op_kind::cos},
                                                           {"tan", op_kind::tan}, {"acos", op_kind::acos},
                                                           {"asin", op_kind::asin}};
      auto u = unary.find(fn);
      if (u != unary.end()) return {emit(u->second, materialise(convert(e.op(0)))), false};
      if (fn == "atan2") {
        int y = materialise(convert(e.op(0)));
        int x = materialise(convert(e.op(1)));
        return {emit(op_kind::atan2, y, x), false};
      }
      throw std::logic_error("lower: unsupported function " + fn);
    }
    throw std::logic_error("lower: unsupported expression node");
  }

  // Dead-code elimination: keep what outputs and guards reach, renumber in order.
  void prune() {
    std::vector<char> live(f_.nodes.size(), 0);
    std::function<void(int)> mark = [&](int n) {
      std::vector<int> stack{n};
      while (!stack.empty()) {
        int k = stack.back();
        stack.pop_back();
        if (k < 0 || live[k]) continue;
        live[k] = 1;
        stack.push_back(f_.nodes[k].a);
        stack.push_back(f_.nodes[k].b);
      }
    };
    for (const auto& o : f_.outputs)
      for (const auto& r : o.values) mark(r.node);
    // Checks of values nothing needs go; the rest keep what they test alive.
    std::vector<ir_guard> guards;
    for (const auto& g : f_.guards)
      if (g.protects < 0 || live[g.protects]) guards.push_back(g);
    f_.guards = guards;
    for (const auto& g : f_.guards) {
      mark(g.node);
      mark(g.scale.node);
    }
    std::vector<int> remap(f_.nodes.size(), -1);
    std::vector<ir_node> kept;
    for (std::size_t k = 0; k < f_.nodes.size(); ++k) {
      if (!live[k]) continue;
      ir_node n = f_.nodes[k];
      if (n.a >= 0) n.a = remap[n.a];
      if (n.b >= 0) n.b = remap[n.b];
      remap[k] = static_cast<int>(kept.size());
      kept.push_back(n);
    }
    f_.nodes = std::move(kept);
    for (auto& g : f_.guards) {
      g.node = remap[g.node];
      g.protects = g.protects >= 0 ? remap[g.protects] : -1;
      if (g.scale.node >= 0) g.scale.node = remap[g.scale.node];
    }
    for (auto& o : f_.outputs)
      for (auto& r : o.values) r.node = remap[r.node];
  }

  const program& p_;
  ir_function f_;
  std::map<ex, atom, ex_is_less> atoms_;
  std::vector<ir_ref> temp_refs_;
  std::vector<bool> temp_done_;
  std::set<std::string> scaled_symbols_;
  std::unordered_map<node_key, int, node_key_hash> hash_;
};

}  // namespace

ir_function lower(const program& p, const std::string& name, const std::string& doc) {
  return lowering(p).run(name, doc);
}

double ir_guard::threshold_in(double epsilon) const {
  if (!(home > 0.0)) return threshold;
  const double a = guard_margin * rounding * epsilon, b = guard_margin * amplification * epsilon;
  const double r = 0.5 * (a + std::sqrt(a * a + 4.0 * b));  // the root of r^2 - a r - b
  return std::max(threshold, r * home);
}

op_counts ir_function::counts() const {
  op_counts c;
  for (const auto& n : nodes) {
    switch (n.op) {
      case op_kind::add:
      case op_kind::sub:
      case op_kind::neg: ++c.add; break;
      case op_kind::mul: ++c.mul; break;
      case op_kind::div: ++c.div; break;
      case op_kind::input:
      case op_kind::constant: break;
      default: ++c.calls[op_name(n.op)];
    }
  }
  for (const auto& o : outputs)
    for (const auto& r : o.values)
      if (r.negated && !(nodes[r.node].op == op_kind::constant)) ++c.add;
  // A guard against a scale multiplies its threshold by the scale's value.
  for (const auto& g : guards)
    if (g.scale.node >= 0) ++c.mul;
  return c;
}

std::size_t ir_function::input_elements() const {
  std::size_t n = 0;
  for (const auto& a : inputs) n += a.size;
  return n;
}

int ir_function::evaluate(const std::vector<std::vector<double>>& in, std::vector<std::vector<double>>& out) const {
  if (in.size() != inputs.size()) throw std::invalid_argument(name + ": wrong number of input arrays");
  for (std::size_t a = 0; a < in.size(); ++a)
    if (in[a].size() != inputs[a].size)
      throw std::invalid_argument(name + ": input " + inputs[a].name + " needs " + std::to_string(inputs[a].size) + " values");
  for (const auto& a : in)
    for (double x : a)
      if (!std::isfinite(x)) return status_non_finite;
  std::vector<double> v(nodes.size());
  std::vector<std::vector<const ir_guard*>> guards_at(nodes.size());
  for (const auto& g : guards) guards_at[g.checked_at()].push_back(&g);
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const ir_node& n = nodes[k];
    const double a = n.a >= 0 ? v[n.a] : 0.0, b = n.b >= 0 ? v[n.b] : 0.0;
    switch (n.op) {
      case op_kind::input: v[k] = in[n.array][n.slot]; break;
      case op_kind::constant: v[k] = n.value; break;
      case op_kind::add: v[k] = a + b; break;
      case op_kind::sub: v[k] = a - b; break;
      case op_kind::neg: v[k] = -a; break;
      case op_kind::mul: v[k] = a * b; break;
      case op_kind::div: v[k] = a / b; break;
      case op_kind::sin: v[k] = std::sin(a); break;
      case op_kind::cos: v[k] = std::cos(a); break;
      case op_kind::tan: v[k] = std::tan(a); break;
      case op_kind::sqrt: v[k] = std::sqrt(a); break;
      case op_kind::atan2: v[k] = std::atan2(a, b); break;
      case op_kind::acos: v[k] = std::acos(a); break;
      case op_kind::asin: v[k] = std::asin(a); break;
    }
    for (const ir_guard* g : guards_at[k]) {
      const double m = g->absolute ? std::fabs(v[g->node]) : v[g->node];
      double t = g->threshold_in(std::numeric_limits<double>::epsilon());
      if (g->scale.node >= 0) t *= g->scale.negated ? -v[g->scale.node] : v[g->scale.node];
      if (g->at_least ? !(m >= t) : !(m <= t)) return g->status;
    }
  }
  out.assign(outputs.size(), {});
  for (std::size_t o = 0; o < outputs.size(); ++o)
    for (const auto& r : outputs[o].values) out[o].push_back(r.negated ? -v[r.node] : v[r.node]);
  return 0;
}

}  // namespace pkmdyn::gen
