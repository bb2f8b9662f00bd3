# Game-loop integration: stepper, interpolation, input recording.
kerb_add_test(test_loop SOURCES test_loop.c LIBS m)
