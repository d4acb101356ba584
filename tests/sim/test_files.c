/* test_files.c: ml_file_read, the one reader of "a built-in name or a path", for each kind of
 * file the program carries. The built-in copies are checked against the tree's files. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "microlift.h"
#include "test.h"

/* The whole of a file in the tree (the tests run at its top), malloc'd. */
static char *tree_file(const char *path) {
  ml_error err;
  return ml_read_file(path, &err);
}

static int write_text(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  fputs(text, f);
  return fclose(f);
}

/* Each kind's built-in by name is the tree's file of that name, to the byte: a failure means
 * a kind looks in the wrong folder or with the wrong ending, or the build embeds another
 * copy than the tree's. */
TEST(builtin_by_name_is_the_tree_file) {
  static const struct {
    ml_file_kind kind;
    const char *name, *tree;
  } k[] = {
      {ML_FILE_SCENARIO, "calm-glide", "scenarios/calm-glide.ini"},
      {ML_FILE_AIRCRAFT, "ash26e", "assets/aircraft/ash26e.ini"},
      {ML_FILE_AERO_TABLE, "ash26e_table1", "assets/aero/ash26e_table1.csv"},
      {ML_FILE_CONTROLS, "lesson-6-ghost-case2", "assets/ghosts/lesson-6-ghost-case2.csv"},
      {ML_FILE_STUDY, "m33-sweep", "studies/m33-sweep.ini"},
  };
  for (size_t i = 0; i < sizeof k / sizeof k[0]; i++) {
    ml_file_text f;
    ml_error err;
    ENSURE(ml_file_is_name(k[i].kind, k[i].name));
    ENSURE(ml_file_read(&f, k[i].kind, k[i].name, NULL, &err) == ML_OK);
    char *disk = tree_file(k[i].tree);
    ENSURE(disk);
    int same = strcmp(disk, f.text) == 0;
    free(disk);
    ENSURE(same && f.builtin && !f.owned);
    ENSURE(strcmp(f.path, k[i].tree) == 0);
    char want[600];
    snprintf(want, sizeof want, "builtin:%s", k[i].name);
    ENSURE(strcmp(f.source, want) == 0);
    ml_file_text_free(&f);
  }
}

/* A name that is no built-in, and a path where there is no file, are input errors that name
 * what was asked for and list the built-ins of that kind (what the user could have meant). */
TEST(missing_names_and_files_say_what_there_is) {
  ml_file_text f;
  ml_error err;
  ENSURE(ml_file_read(&f, ML_FILE_SCENARIO, "no-such", NULL, &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "no-such: unknown scenario") && strstr(err.msg, "calm-glide") &&
         strstr(err.msg, "lesson-1-turns"));
  ENSURE(!strstr(err.msg, "ash26e")); /* another kind's built-in is not offered */
  ml_file_text_free(&f);
  ENSURE(ml_file_read(&f, ML_FILE_STUDY, "/nonexistent/s.ini", NULL, &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "/nonexistent/s.ini: cannot open: no such file") &&
         strstr(err.msg, "paper-claims") && strstr(err.msg, "m33-sweep"));
  ml_file_text_free(&f);
  /* a name with the kind's ending is a path: "calm-glide.ini" is not the built-in */
  ENSURE(!ml_file_is_name(ML_FILE_SCENARIO, "calm-glide.ini"));
  ENSURE(ml_file_read(&f, ML_FILE_SCENARIO, "/nonexistent/calm-glide.ini", NULL, &err) ==
         ML_EINPUT);
  ml_file_text_free(&f);
}

/* A file on disk is read, even at a built-in's place in the tree (an edited copy wins); where
 * none is there, that place gives the built-in copy (a lesson's ghost, assets/ghosts/..., flies
 * from any folder). A failure means a user's file is shadowed by the program's copy or a
 * lesson's ghost needs the source tree. */
TEST(disk_first_then_the_builtin_at_its_place) {
  char dir[] = "/tmp/ml_files_XXXXXX", cwd[4096];
  ENSURE(mkdtemp(dir) && getcwd(cwd, sizeof cwd));
  ENSURE(chdir(dir) == 0);
  ml_file_text f, g;
  ml_error err;
  ml_status st =
      ml_file_read(&f, ML_FILE_CONTROLS, "assets/ghosts/lesson-7-ghost-case3.csv", NULL, &err);
  int ok = mkdir("scenarios", 0700) == 0 &&
           write_text("scenarios/calm-glide.ini", "; an edited copy\n") == 0;
  ml_status st2 = ml_file_read(&g, ML_FILE_SCENARIO, "scenarios/calm-glide.ini", NULL, &err);
  unlink("scenarios/calm-glide.ini");
  rmdir("scenarios");
  ENSURE(chdir(cwd) == 0);
  rmdir(dir);
  ENSURE(ok && st == ML_OK && st2 == ML_OK);
  ENSURE(f.builtin && strcmp(f.path, "assets/ghosts/lesson-7-ghost-case3.csv") == 0);
  ENSURE(f.text == ml_builtin_file("assets/ghosts/lesson-7-ghost-case3.csv"));
  ENSURE(!g.builtin && g.owned && strcmp(g.text, "; an edited copy\n") == 0);
  ENSURE(strcmp(g.source, "scenarios/calm-glide.ini") == 0);
  ml_file_text_free(&f);
  ml_file_text_free(&g);
}

/* A file another names is found beside it: on disk in its folder, and beside a built-in among
 * the built-ins only ("../aero/x.csv" from assets/aircraft/), never on disk. */
TEST(beside_another_file) {
  char dir[] = "/tmp/ml_files_XXXXXX", ac[300], tab[300];
  ENSURE(mkdtemp(dir));
  snprintf(ac, sizeof ac, "%s/plane.ini", dir);
  snprintf(tab, sizeof tab, "%s/t.csv", dir);
  ENSURE(write_text(tab, "alpha_deg\n") == 0);
  ml_file_text plane = {.text = ""}, f;
  snprintf(plane.path, sizeof plane.path, "%s", ac);
  ml_error err;
  ml_status st = ml_file_read(&f, ML_FILE_AERO_TABLE, "t.csv", &plane, &err);
  unlink(tab);
  rmdir(dir);
  ENSURE(st == ML_OK && !f.builtin && strcmp(f.path, tab) == 0);
  ENSURE(strcmp(f.text, "alpha_deg\n") == 0);
  ml_file_text_free(&f);

  ml_file_text builtin;
  ENSURE(ml_file_read(&builtin, ML_FILE_AIRCRAFT, "ash26e", NULL, &err) == ML_OK);
  ENSURE(ml_file_read(&f, ML_FILE_AERO_TABLE, "../aero/ash26e_table1.csv", &builtin, &err) ==
         ML_OK);
  ENSURE(f.builtin && strcmp(f.path, "assets/aero/ash26e_table1.csv") == 0);
  ml_file_text_free(&f);
  /* the tree has this file, but a built-in names built-ins only */
  ENSURE(ml_file_read(&f, ML_FILE_AERO_TABLE, "../../CMakeLists.txt", &builtin, &err) == ML_EINPUT);
  ENSURE(strstr(err.msg, "builtin:ash26e") && strstr(err.msg, "not built in"));
  ml_file_text_free(&f);
  ml_file_text_free(&builtin);
}
