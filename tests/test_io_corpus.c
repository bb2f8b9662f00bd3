/* SPDX-License-Identifier: MIT */
/* Each malformed file under tests/data/io names the error it must give in
 * its first line: "# expect: line N key K [message TEXT]" (K "-" or
 * nothing for no key; TEXT, when given, must appear in the message). Run
 * with the file as argument. With --directory DIR or --size-limit DIR it
 * checks instead the errors no file in the corpus can hold: a directory
 * given as a file, and files at and past KERB_IO_MAX_FILE_SIZE (written
 * into DIR). */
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
    /* The expectation ends at the first line break of any kind (a corpus
     * file may end its lines with CR alone); a byte order mark may precede
     * it. */
    first[strcspn(first, "\r\n")] = '\0';
    const char *expect = first;
    if (memcmp(expect, "\xEF\xBB\xBF", 3) == 0) expect += 3;
    int line = -1;
    char key[64] = "";
    const int got = sscanf(expect, "# expect: line %d key %63s", &line, key);
    assert_true(got >= 1);
    if (strcmp(key, "-") == 0 || strcmp(key, "message") == 0) key[0] = '\0';
    const char *message = strstr(expect, " message ");
    if (message) message += strlen(" message ");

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
    if (message && !strstr(err.message, message)) {
        print_error("message '%s' does not say '%s'\n", err.message, message);
        fail();
    }
}

static const char *scratch_dir;

/* A directory named as a file: a read error that says so, from each reader. */
static void test_directory_is_not_a_file(void **state) {
    (void)state;
    kerb_io_error err;
    char msg[600];
    kerb_input_script script = {NULL, 0, 0, 0};
    assert_int_equal(kerb_input_script_load(scratch_dir, &script, &err), KERB_IO_ERROR_OPEN);
    print_message("%s\n", kerb_io_error_format(&err, msg, sizeof msg));
    assert_string_equal(err.file, scratch_dir);
    assert_int_equal(err.line, 0);
    assert_non_null(strstr(err.message, "is a directory"));
    kerb_car_def def;
    assert_int_equal(kerb_io_car_load(scratch_dir, &def, NULL, &err), KERB_IO_ERROR_OPEN);
    assert_non_null(strstr(err.message, "is a directory"));
    static kerb_track track;
    assert_int_equal(kerb_io_track_load(scratch_dir, &track, &err), KERB_IO_ERROR_OPEN);
    assert_non_null(strstr(err.message, "is a directory"));
}

/* A valid script of exactly `size` bytes: a header, one row, and a comment
 * that fills the rest. */
static void write_script_of_size(const char *path, long size) {
    static const char head[] = "t,throttle,brake,steer\n0,0.5,0,0\n#";
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fputs(head, f) >= 0, 1);
    static char fill[1 << 16];
    memset(fill, 'x', sizeof fill);
    long left = size - (long)strlen(head) - 1;
    while (left > 0) {
        const size_t n = left < (long)sizeof fill ? (size_t)left : sizeof fill;
        assert_int_equal(fwrite(fill, 1, n, f), n);
        left -= (long)n;
    }
    fputc('\n', f);
    assert_int_equal(fclose(f), 0);
}

/* KERB_IO_MAX_FILE_SIZE is the largest file read: one byte more is refused
 * with a message that gives the limit; the limit and one byte less are read. */
static void test_size_limit_is_exact(void **state) {
    (void)state;
    char path[1024];
    snprintf(path, sizeof path, "%s/size_limit.csv", scratch_dir);
    const long sizes[3] = {KERB_IO_MAX_FILE_SIZE - 1, KERB_IO_MAX_FILE_SIZE, KERB_IO_MAX_FILE_SIZE + 1};
    for (int i = 0; i < 3; ++i) {
        write_script_of_size(path, sizes[i]);
        kerb_input_script script = {NULL, 0, 0, 0};
        kerb_io_error err;
        const kerb_io_result r = kerb_input_script_load(path, &script, &err);
        if (sizes[i] <= KERB_IO_MAX_FILE_SIZE) {
            assert_int_equal(r, KERB_IO_OK);
            assert_int_equal(script.row_count, 1);
            kerb_input_script_free(&script);
        } else {
            char msg[600];
            print_message("%s\n", kerb_io_error_format(&err, msg, sizeof msg));
            assert_int_equal(r, KERB_IO_ERROR_OPEN);
            assert_int_equal(err.line, 0);
            assert_non_null(strstr(err.message, "67108864"));
            assert_null(script.rows);
        }
    }
    remove(path);
}

int main(int argc, char **argv) {
    if (argc == 3 && strcmp(argv[1], "--directory") == 0) {
        scratch_dir = argv[2];
        const struct CMUnitTest tests[] = {cmocka_unit_test(test_directory_is_not_a_file)};
        return cmocka_run_group_tests(tests, NULL, NULL);
    }
    if (argc == 3 && strcmp(argv[1], "--size-limit") == 0) {
        scratch_dir = argv[2];
        const struct CMUnitTest tests[] = {cmocka_unit_test(test_size_limit_is_exact)};
        return cmocka_run_group_tests(tests, NULL, NULL);
    }
    if (argc != 2) {
        fprintf(stderr, "usage: test_io_corpus FILE | --directory DIR | --size-limit DIR\n");
        return 2;
    }
    corpus_file = argv[1];
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_file_gives_expected_error)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
