# Reference trajectories (spec 6): polynomial evaluation and fit, CSV reader.
fingersmc_add_test(test_reference
  SOURCES test_reference.cpp
  LIBS fingersmc::io
  DEFS FINGERSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LABELS reference)
fingersmc_add_test(test_reference_csv
  SOURCES test_reference_csv.cpp
  LIBS fingersmc::io
  DEFS FINGERSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LABELS reference)
