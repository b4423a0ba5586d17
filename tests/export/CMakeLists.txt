# The CalculiX export checked by running CalculiX (Debian calculix-ccx) on the decks.
vbi_add_test(test_calculix SOURCES test_calculix.cpp
  DEPS vbi::simulation vbi::bridges vbi::fem fmt::fmt LABELS verification TIMEOUT 900)
