#include "doe/flight_variant_outcome.h"

#include <cmath>
#include <cstdio>

#include "doe/design_search.h"
#include "doe/flight_variant.h"

namespace vodoe::doe {
namespace {

std::string Fixed(double x, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}

VariantDesignQuote Quote(const SearchDesign& d, double target) {
  return {.found = true,
          .name = d.name,
          .flights = d.flights,
          .cost = d.cost,
          .joint_low = d.joint_low,
          .joint_high = d.joint_high,
          .reaches = d.joint_low >= target};
}

// Whether `d` is a design of `variant` on the scenario's own factor levels: the level sets of
// studies.plan.search.levels fly the scenario's flight and are compared on their own, not here.
bool OfVariant(const SearchDesign& d, int variant) { return d.variant == variant && d.level_set < 0; }

// The cheapest design of the variant whose lower bound reaches the target (ties: fewer flights);
// when none does, the highest lower bound (ties: the cheaper).
const SearchDesign* Best(const std::vector<SearchDesign>& screened, int variant, double target) {
  const SearchDesign* best = nullptr;
  for (const SearchDesign& d : screened) {
    if (!OfVariant(d, variant) || d.joint_low < target) continue;
    if (!best || d.cost < best->cost || (d.cost == best->cost && d.flights < best->flights)) best = &d;
  }
  if (!best) {
    for (const SearchDesign& d : screened) {
      if (!OfVariant(d, variant)) continue;
      if (!best || d.joint_low > best->joint_low || (d.joint_low == best->joint_low && d.cost < best->cost)) best = &d;
    }
  }
  return best;
}

// The design of `variant` with the same fraction and flights per cell as `of`.
VariantDesignQuote SameAllocation(const std::vector<SearchDesign>& screened, const SearchDesign& of, int variant,
                                  double target) {
  for (const SearchDesign& d : screened) {
    if (OfVariant(d, variant) && d.fraction == of.fraction && d.counts == of.counts) return Quote(d, target);
  }
  return {};
}

// "0.81–0.90"; one number when the bounds agree (a single target: the product is the minimum).
std::string Power(const VariantDesignQuote& q) {
  const std::string low = Fixed(q.joint_low, 2), high = Fixed(q.joint_high, 2);
  return low == high ? low : low + "–" + high;
}

// "'NAME' (32 flights, cost 92.3, joint power 0.81–0.90)".
std::string Described(const VariantDesignQuote& q) {
  return "'" + q.name + "' (" + std::to_string(q.flights) + " flights, cost " + Fixed(q.cost, 1) + ", joint power " +
         Power(q) + ")";
}

// "32 % less than" / "12 % more than" / "as much as".
std::string Relative(double cost, double base) {
  if (!(base > 0.0)) return "against";
  const double change = 100.0 * (cost / base - 1.0);
  if (std::fabs(change) < 0.5) return "as much as";
  return Fixed(std::fabs(change), 0) + " % " + (change < 0.0 ? "less than" : "more than");
}

std::string Summary(const FlightVariantOutcome& v, const FlightVariantOutcome& base, double target) {
  const std::string goal = Fixed(target, 2);
  const VariantDesignQuote& b = base.best;
  const VariantDesignQuote& o = v.best;
  if (&v == &base) {
    if (!b.found) return "The scenario's flight has no screened design.";
    return b.reaches ? "With the scenario's flight, the cheapest design whose analytic joint power reaches " + goal + " is " +
                           Described(b) + "."
                     : "With the scenario's flight, no design reaches a joint power of " + goal +
                           " analytically; the strongest is " + Described(b) + ".";
  }
  if (!o.found || !b.found) return "This variant has no screened design to compare.";
  std::string s;
  if (o.reaches && b.reaches) {
    s = "Its cheapest design whose analytic joint power reaches " + goal + ", " + Described(o) + ", costs " +
        Relative(o.cost, b.cost) + " the scenario's flight's, " + Described(b) + ".";
  } else if (o.reaches) {
    s = "Its cheapest design whose analytic joint power reaches " + goal + " is " + Described(o) +
        "; with the scenario's flight no design reaches it (the strongest is " + Described(b) + ").";
  } else if (b.reaches) {
    s = "No design of this variant reaches a joint power of " + goal + " analytically (the strongest is " + Described(o) +
        "), while the scenario's flight's " + Described(b) + " does.";
  } else {
    s = "Neither this variant nor the scenario's flight has a design whose analytic joint power reaches " + goal +
        ": the strongest are " + Described(o) + " and " + Described(b) + ".";
  }
  const VariantDesignQuote& same = v.base_design;
  if (same.found) {
    const std::string relative = Relative(same.cost, b.cost);
    const std::string power = Power(same) == Power(b) ? "its joint power stays " + Power(b)
                                                      : "its joint power is " + Power(same) + " instead of " + Power(b);
    if (same.name == o.name) {
      s += " It is the scenario's flight's allocation, flown under this variant: " + power + ".";
    } else {
      s += " Flown under this variant, the scenario's flight's design costs " +
           (relative == "as much as" ? "the same, " + Fixed(same.cost, 1)
                                     : Fixed(same.cost, 1) + " (" + relative + " its " + Fixed(b.cost, 1) + ")") +
           ", and " + power + ".";
    }
  }
  return s;
}

}  // namespace

std::vector<FlightVariantOutcome> SummariseFlightVariants(const std::vector<FlightVariant>& variants,
                                                          const std::vector<SearchDesign>& screened, double target) {
  std::vector<FlightVariantOutcome> out;
  for (std::size_t v = 0; v < variants.size(); ++v) {
    FlightVariantOutcome o;
    o.name = variants[v].name;
    o.changes = variants[v].changes;
    o.cell_settings = variants[v].cell_settings;
    o.same_as = variants[v].same_as;
    if (const SearchDesign* best = Best(screened, static_cast<int>(v), target)) o.best = Quote(*best, target);
    out.push_back(std::move(o));
  }
  // The scenario's flight's best design, and its allocation under each variant.
  const SearchDesign* base = Best(screened, 0, target);
  for (std::size_t v = 0; v < out.size(); ++v) {
    if (v > 0 && base) out[v].base_design = SameAllocation(screened, *base, static_cast<int>(v), target);
    out[v].summary = Summary(out[v], out.front(), target);
  }
  return out;
}

}  // namespace vodoe::doe
