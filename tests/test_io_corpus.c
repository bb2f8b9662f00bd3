/* SPDX-License-Identifier: MIT */
/* Each malformed file under tests/data/io names the error it must give in
 * its first line: "# expect: line N key K". Run with the file as argument. */
#include "kerb_test.h"

#include "kerb/kerb_io.h"

static const char *corpus_file;

static void test_file_gives_expected_error(void **state) {
    (void)state;
    FILE *f = fopen(corpus_file, "r");
    assert_non_null(f);
    char first[256] = "";
    assert_non_null(fgets(first, sizeof first, f));
    fclose(f);
    int line = -1;
    char key[64] = "";
    const int got = sscanf(first, "# expect: line %d key %63s", &line, key);
    assert_true(got >= 1);

    kerb_io_error err;
    memset(&err, 0, sizeof err);
    kerb_io_result res;
    const char *base = strrchr(corpus_file, '/');
    base = base ? base + 1 : corpus_file;
    if (strncmp(base, "car_", 4) == 0) {
        kerb_car_def def, before;
        memset(&def, 0x5a, sizeof def);
        before = def;
        kerb_io_published pub, pub_before;
        memset(&pub, 0x5a, sizeof pub);
        pub_before = pub;
        res = kerb_io_car_load(corpus_file, &def, &pub, &err);
        assert_memory_equal(&def, &before, sizeof def);
        assert_memory_equal(&pub, &pub_before, sizeof pub);
    } else if (strncmp(base, "script_", 7) == 0) {
        kerb_input_script script = {NULL, 0, 0, 0};
        res = kerb_input_script_load(corpus_file, &script, &err);
        assert_null(script.rows);
        assert_int_equal(script.row_count, 0);
    } else {
        static kerb_track track, before;
        memset(&track, 0x5a, sizeof track);
        before = track;
        res = kerb_io_track_load(corpus_file, &track, &err);
        assert_memory_equal(&track, &before, sizeof track);
    }
    char msg[600];
    print_message("%s\n", kerb_io_error_format(&err, msg, sizeof msg));
    assert_int_equal(res, KERB_IO_ERROR_PARSE);
    assert_string_equal(err.file, corpus_file);
    assert_int_equal(err.line, line);
    assert_string_equal(err.key, key);
    assert_true(strlen(err.message) > 0);
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: test_io_corpus FILE\n");
        return 2;
    }
    corpus_file = argv[1];
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_file_gives_expected_error)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
