// Plugins the host must refuse, one per library (AAM_TEST_VARIANT_<name>
// picks which): each table is right except for the one field named.
#include <aam/filter.h>

#if !defined(AAM_TEST_VARIANT_nosymbol) && !defined(AAM_TEST_VARIANT_nulltable)
namespace {

class Nothing : public aam::Filter {
public:
  const aam::FilterInfo& info() const override {
    static const aam::FilterInfo info{"bad_plugin_filter",
                                      "Never listed",
                                      "Belongs to a refused plugin.",
                                      aam::FilterCategory::Measure,
                                      {},
                                      {}};
    return info;
  }
  aam::FilterResult apply(aam::Document&, const aam::ParamSet&, aam::Progress&) const override { return {}; }
};

const Nothing kNothing;
const aam::Filter* const kFilters[] = {&kNothing};

aam_plugin_v1 make_table() {
  aam_plugin_v1 t = {AAM_FILTER_ABI_VERSION,
                     AAMIO_VERSION_NUMBER,
                     aam::build_flags(),
                     static_cast<uint32_t>(sizeof(aam::Document)),
                     "bad",
                     1,
                     kFilters};
#if defined(AAM_TEST_VARIANT_badabi)
  t.abi_version = AAM_FILTER_ABI_VERSION + 1;
#elif defined(AAM_TEST_VARIANT_badversion)
  t.aamio_version = AAMIO_VERSION_NUMBER + 100; // the next minor version
#elif defined(AAM_TEST_VARIANT_badflags)
  t.build_flags = aam::build_flags() ^ 4u; // as if built with _GLIBCXX_DEBUG (or without)
#elif defined(AAM_TEST_VARIANT_badsize)
  t.document_size = static_cast<uint32_t>(sizeof(aam::Document) + 8);
#endif
  return t;
}

} // namespace
#endif

#if defined(AAM_TEST_VARIANT_nosymbol)
// A shared library with some other export, but no entry point.
extern "C" __attribute__((visibility("default"))) int aam_plugin_entry_misspelt() {
  return 1;
}
#elif defined(AAM_TEST_VARIANT_nulltable)
extern "C" __attribute__((visibility("default"))) const aam_plugin_v1* aam_plugin_entry(void) {
  return nullptr;
}
#else
extern "C" __attribute__((visibility("default"))) const aam_plugin_v1* aam_plugin_entry(void) {
  static const aam_plugin_v1 table = make_table();
  return &table;
}
#endif
