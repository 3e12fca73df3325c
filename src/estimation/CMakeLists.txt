# estimation/: the USV estimator and predictor that run on the UAV (DESIGN.md §8).
set(_estimation_deps deckland::math)
if(TARGET deckland_sensing)
  list(APPEND _estimation_deps deckland::sensing)
endif()
deckland_module(estimation
  SOURCES chi_square.cpp usv_model.cpp wave_frequency_identifier.cpp wave_encounter.cpp
          wave_identification_job.cpp
          usv_estimator.cpp usv_estimator_intake.cpp usv_estimator_update.cpp
          usv_predictor.cpp
  DEPS ${_estimation_deps})
deckland_test(estimation_test
  SOURCES test/chi_square_test.cpp test/usv_model_test.cpp test/wave_identifier_test.cpp
          test/wave_encounter_test.cpp
          test/estimator_consistency_test.cpp test/estimator_robustness_test.cpp
          test/predictor_test.cpp
  DEPS deckland::estimation)
