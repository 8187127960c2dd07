// Test plugin "testmixed": an acceptable table holding one good filter and
// entries the host must skip one by one (a null entry, an id that is not
// snake_case, a default outside its own range, a parameter declared twice).
#include <aam/filter.h>

namespace {

using namespace aam;

class Described : public Filter {
public:
  explicit Described(FilterInfo info) : info_(std::move(info)) {}
  const FilterInfo& info() const override { return info_; }
  FilterResult apply(Document&, const ParamSet&, Progress&) const override {
    FilterResult r;
    r.summary = "did nothing";
    return r;
  }

private:
  FilterInfo info_;
};

ParamSpec float_param(std::string name, double def, double min, double max) {
  ParamSpec p;
  p.name = std::move(name);
  p.type = ParamType::Float;
  p.default_value = def;
  p.min = min;
  p.max = max;
  return p;
}

const Described kOk{
    {"mixed_ok", "OK", "Does nothing.", FilterCategory::Measure, {float_param("x", 1, 0, 2)}, {}}};
const Described kBadId{
    {"Mixed Bad", "Bad id", "Has an id with capitals and a space.", FilterCategory::Measure, {}, {}}};
const Described kBadDefault{{"mixed_bad_default",
                             "Bad default",
                             "Its default is out of range.",
                             FilterCategory::Measure,
                             {float_param("x", 5, 0, 2)},
                             {}}};
const Described kTwice{{"mixed_twice",
                        "Twice",
                        "Declares x twice.",
                        FilterCategory::Measure,
                        {float_param("x", 1, 0, 2), float_param("x", 1, 0, 2)},
                        {}}};

} // namespace

AAM_DECLARE_PLUGIN("testmixed", &kBadId, nullptr, &kOk, &kBadDefault, &kTwice);
