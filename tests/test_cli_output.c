/* SPDX-License-Identifier: MIT */
/*
 * The command's outputs: a device, FIFO or "-" is written into, never
 * replaced; no output replaces any input, whichever option named it; the outputs of one run
 * appear together or not at all (a missing folder, a full disk); and SIGINT, SIGTERM, SIGHUP
 * and a closed pipe leave no temporary file.
 */
#include "gptest.h"
#include "image/image.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* A real photograph shrunk to w x h, as PFM at `name` in the case's folder. Borrowed, and
 * kept (unlike gpt_tmp's rotating buffers) for the case's life: up to 4 per case. */
static const char *
photo(const char *name, const char *photo_name, int w, int h)
{
    static char paths[4][1024];
    static int next;
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gpt_real_image(ctx, photo_name, w, h);
    char *path = paths[next++ % 4];
    snprintf(path, sizeof paths[0], "%s", gpt_tmp(name));
    GPT_OK(gp_image_write(ctx, img, path, NULL));
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
    return path;
}

static void
stamp(const char *path, struct stat *sb)
{
    GPT_REQUIRE(stat(path, sb) == 0);
}

static bool
unchanged(const char *path, const struct stat *before)
{
    struct stat now;
    return stat(path, &now) == 0 && now.st_ino == before->st_ino &&
           now.st_size == before->st_size && now.st_mtim.tv_sec == before->st_mtim.tv_sec &&
           now.st_mtim.tv_nsec == before->st_mtim.tv_nsec;
}

static bool
is_char_device(const char *path)
{
    struct stat sb;
    return lstat(path, &sb) == 0 && S_ISCHR(sb.st_mode);
}

/* Item 1: /dev/null and /dev/full made with mknod here, never the real ones. */
GP_TEST(device_is_written_not_replaced)
{
    const char *in = photo("in.pfm", "sunset", 32, 16);
    char null_dev[1024], full_dev[1024];
    snprintf(null_dev, sizeof null_dev, "%s", gpt_tmp("null"));
    snprintf(full_dev, sizeof full_dev, "%s", gpt_tmp("full"));
    GPT_REQUIRE(mknod(null_dev, S_IFCHR | 0666, makedev(1, 3)) == 0);
    GPT_REQUIRE(mknod(full_dev, S_IFCHR | 0666, makedev(1, 7)) == 0);
    GPT_CHECK_MSG(gpt_clif("convert '%s' '%s' --format pfm", in, null_dev) == 0, "%s",
                  gpt_cli_stderr());
    GPT_CHECK(is_char_device(null_dev));
    GPT_CHECK_MSG(gpt_clif("print '%s' -o '%s' --frames 4 --iterations 1 -q", in, null_dev) == 0,
                  "%s", gpt_cli_stderr());
    GPT_CHECK(is_char_device(null_dev));
    GPT_CHECK(!gpt_file_exists(gpt_tmp("null.json"))); /* no report beside a device */
    /* /dev/full: the write fails, exit 3 naming it, and the node stays */
    GPT_CHECK(gpt_clif("convert '%s' '%s' --format exr", in, full_dev) == 3);
    GPT_CHECK(strstr(gpt_cli_stderr(), full_dev) != NULL);
    GPT_CHECK(is_char_device(full_dev));
    GPT_CHECK(gpt_clif("print '%s' -o '%s' --frames 4 --iterations 1 -q", in, full_dev) == 3);
    GPT_CHECK(is_char_device(full_dev));
    /* a directory is refused, with no temporary left in it */
    GPT_REQUIRE(mkdir(gpt_tmp("dir"), 0755) == 0);
    GPT_CHECK(gpt_clif("convert '%s' '%s' --format pfm", in, gpt_tmp("dir")) == 3);
    GPT_CHECK(strstr(gpt_cli_stderr(), "directory") != NULL);
    /* 7 = in.pfm, null, full, dir and the harness's own two side files are elsewhere */
    GPT_CHECK(gpt_dir_count_matching(gpt_tmpdir(), ".tmp-") == 0);
}

/* Item 1: a FIFO output is written into, with its reader. */
GP_TEST(fifo_output_is_written_into)
{
    const char *in = photo("in.pfm", "sunset", 32, 16);
    char fifo[1024];
    snprintf(fifo, sizeof fifo, "%s", gpt_tmp("out.fifo"));
    GPT_REQUIRE(mkfifo(fifo, 0644) == 0);
    GPT_CHECK(gpt_clif("convert '%s' '%s' --format pfm & cat '%s' > '%s'; wait", in, fifo, fifo,
                       gpt_tmp("copy.pfm")) == 0);
    struct stat sb;
    stamp(gpt_tmp("copy.pfm"), &sb);
    GPT_CHECK(sb.st_size > 32 * 16 * 12);
    GPT_CHECK(lstat(fifo, &sb) == 0 && S_ISFIFO(sb.st_mode));
}

/* Item 2: --probe, --report, --json's inputs, render -o, report -o, eval --report and gamut
 * appearance -o: no output may replace any input. */
GP_TEST(no_output_replaces_an_input)
{
    const char *in = photo("in.pfm", "sunset", 32, 16);
    char probe[1024], inks[1024], json[1024];
    snprintf(probe, sizeof probe, "%s", photo("probe.pfm", "city", 64, 32));
    snprintf(inks, sizeof inks, "%s", gpt_tmp("c.tif"));
    snprintf(json, sizeof json, "%s", gpt_tmp("c.json"));
    struct stat p0, i0;
    stamp(probe, &p0);
    stamp(in, &i0);
    const char *tilt = "--scenario tilt --frames 4 --iterations 1 -q";
    GPT_CHECK(gpt_clif("print '%s' -o '%s' %s --probe '%s'", in, probe, tilt, probe) == 1);
    GPT_CHECK(strstr(gpt_cli_stderr(), "overwrite") != NULL);
    GPT_CHECK(gpt_clif("print '%s' -o '%s' %s --probe '%s' --report '%s'", in, inks, tilt, probe,
                       probe) == 1);
    GPT_CHECK(!gpt_file_exists(inks));
    GPT_CHECK_MSG(gpt_clif("print '%s' -o '%s' %s --probe '%s'", in, inks, tilt, probe) == 0, "%s",
                  gpt_cli_stderr());
    /* render and report take the probe from the report JSON: still an input */
    GPT_CHECK(gpt_clif("render '%s' -o '%s' --frame 0", inks, probe) == 1);
    GPT_CHECK(strstr(gpt_cli_stderr(), probe) != NULL);
    GPT_CHECK(gpt_clif("render '%s' -o '%s' --frame 0", inks, json) == 1);
    GPT_CHECK(gpt_clif("report '%s' -o '%s'", inks, probe) == 1);
    GPT_CHECK(gpt_clif("report '%s' -o '%s'", inks, json) == 1);
    GPT_CHECK(gpt_clif("eval '%s' --hdr '%s' %s --probe '%s' --report '%s'", inks, in, tilt, probe,
                       probe) == 1);
    GPT_CHECK(gpt_clif("gamut virtual -o '%s' --levels 2", gpt_tmp("g.csv")) == 0);
    GPT_CHECK(gpt_clif("gamut appearance '%s' --scenario tilt --probe '%s' -o '%s'",
                       gpt_tmp("g.csv"), probe, probe) == 1);
    GPT_CHECK(gpt_clif("gamut appearance '%s' -o '%s'", gpt_tmp("g.csv"), gpt_tmp("g.csv")) == 1);
    /* two outputs of one run on one path */
    GPT_CHECK(gpt_clif("render '%s' -o '%s' -o '%s' --frame 0", inks, gpt_tmp("a.png"),
                       gpt_tmp("a.png")) == 1);
    GPT_CHECK(unchanged(probe, &p0));
    GPT_CHECK(unchanged(in, &i0));
    GPT_CHECK(gpt_dir_count_matching(gpt_tmpdir(), ".tmp-") == 0);
}

/* Item 3: a report that cannot be written leaves no ink map. */
GP_TEST(outputs_of_a_run_appear_together)
{
    const char *in = photo("in.pfm", "sunset", 32, 16);
    GPT_CHECK(gpt_clif("print '%s' -o '%s' --report '%s' --frames 4 --iterations 1 -q", in,
                       gpt_tmp("y.tif"), gpt_tmp("nodir/y.json")) == 3);
    GPT_CHECK(strstr(gpt_cli_stderr(), "nodir/y.json") != NULL);
    GPT_CHECK(!gpt_file_exists(gpt_tmp("y.tif")));
    /* a frame sequence whose last frame cannot be written leaves the old frames */
    GPT_CHECK(gpt_clif("print '%s' -o '%s' --frames 3 --iterations 1 -q", in, gpt_tmp("c.tif")) ==
              0);
    GPT_CHECK(gpt_clif("render '%s' -o '%s'", gpt_tmp("c.tif"), gpt_tmp("f%d.png")) == 0);
    struct stat f0, f1;
    stamp(gpt_tmp("f0.png"), &f0);
    stamp(gpt_tmp("f1.png"), &f1);
    /* frame 2 cannot replace a folder */
    GPT_REQUIRE(unlink(gpt_tmp("f2.png")) == 0 && mkdir(gpt_tmp("f2.png"), 0755) == 0);
    GPT_CHECK(
        gpt_clif("render '%s' -o '%s' --auto-exposure", gpt_tmp("c.tif"), gpt_tmp("f%d.png")) == 3);
    GPT_CHECK(unchanged(gpt_tmp("f0.png"), &f0));
    GPT_CHECK(unchanged(gpt_tmp("f1.png"), &f1));
    GPT_CHECK(gpt_dir_count_matching(gpt_tmpdir(), ".tmp-") == 0);
}

static long
file_size(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 ? (long)sb.st_size : -1;
}

static long
pages(long bytes)
{
    return (bytes + 4095) / 4096;
}

/* Item 3 on a full disk: a small tmpfs holding the old ink map and report, and room for the
 * new ink map but not its report. Without tmpfs: RLIMIT_FSIZE below the report's size. */
GP_TEST(full_disk_leaves_the_old_pair)
{
    const char *small = photo("small.pfm", "sunset", 16, 8);
    const char *big = photo("big.pfm", "city", 96, 48);
    /* the sizes, measured on the normal disk first */
    GPT_REQUIRE(
        gpt_clif("print '%s' -o '%s' --frames 4 --iterations 1 -q", small, gpt_tmp("o.tif")) == 0);
    GPT_REQUIRE(
        gpt_clif("print '%s' -o '%s' --frames 20 --iterations 1 -q", big, gpt_tmp("n.tif")) == 0);
    long old_pages = pages(file_size(gpt_tmp("o.tif"))) + pages(file_size(gpt_tmp("o.json")));
    long new_tif = pages(file_size(gpt_tmp("n.tif"))), new_json = file_size(gpt_tmp("n.json"));
    /* Exactly the pages of the old pair and the new ink map: the report finds none free. */
    const char *disk = gpt_small_disk((int)(4 * (old_pages + new_tif)));
    char inks[1200], json[1200];
    if (disk) {
        snprintf(inks, sizeof inks, "%s/c.tif", disk);
        snprintf(json, sizeof json, "%s/c.json", disk);
        GPT_REQUIRE(gpt_clif("print '%s' -o '%s' --frames 4 --iterations 1 -q", small, inks) == 0);
        struct stat t0, j0;
        stamp(inks, &t0);
        stamp(json, &j0);
        GPT_CHECK(gpt_clif("print '%s' -o '%s' --frames 20 --iterations 1 -q", big, inks) == 3);
        GPT_CHECK(strstr(gpt_cli_stderr(), disk) != NULL);
        GPT_CHECK(unchanged(inks, &t0));
        GPT_CHECK(unchanged(json, &j0));
        GPT_CHECK(gpt_dir_count(disk) == 2);
    }
    /* RLIMIT_FSIZE: the larger of the new ink map and report exceeds the limit, the other not */
    snprintf(inks, sizeof inks, "%s", gpt_tmp("r.tif"));
    GPT_REQUIRE(gpt_clif("print '%s' -o '%s' --frames 4 --iterations 1 -q", small, inks) == 0);
    struct stat t1, j1;
    stamp(inks, &t1);
    stamp(gpt_tmp("r.json"), &j1);
    long larger = file_size(gpt_tmp("n.tif")), smaller = new_json;
    if (smaller > larger) {
        long t = larger;
        larger = smaller;
        smaller = t;
    }
    long limit_blocks = (larger - 1) / 512;
    GPT_REQUIRE(smaller < limit_blocks * 512);
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "print '%s' -o '%s' --frames 20 --iterations 1 -q", big, inks);
    char shell[8192];
    snprintf(shell, sizeof shell, "ulimit -f %ld; exec '%s' %s 2>'%s'", limit_blocks, GP_CLI_PATH,
             cmd, gpt_tmp("err.txt"));
    int rc = system(shell);
    GPT_CHECK(WIFEXITED(rc) && WEXITSTATUS(rc) == 3);
    GPT_CHECK(unchanged(inks, &t1));
    GPT_CHECK(unchanged(gpt_tmp("r.json"), &j1));
    GPT_CHECK(gpt_dir_count_matching(gpt_tmpdir(), ".tmp-") == 0);
}

/* Starts the command with default signal dispositions (a shell's background job would ignore
 * SIGINT), its output and error to /dev/null. */
static pid_t
start(char *const argv[])
{
    pid_t pid = fork();
    GPT_REQUIRE(pid >= 0);
    if (pid == 0) {
        signal(SIGINT, SIG_DFL);
        signal(SIGTERM, SIG_DFL);
        signal(SIGHUP, SIG_DFL);
        int devnull = open("/dev/null", O_RDWR);
        dup2(devnull, STDOUT_FILENO);
        dup2(devnull, STDERR_FILENO);
        execv(GP_CLI_PATH, argv);
        _exit(127);
    }
    return pid;
}

static int
count_temps(const char *dir_a, const char *dir_b)
{
    return gpt_dir_count_matching(dir_a, ".tmp-") + gpt_dir_count_matching(dir_b, "glossprint-");
}

/* Whether the run's main thread (the one that runs the library) is asleep in nanosleep: 1 yes,
 * 0 no, -1 if /proc cannot tell (no /proc/PID/syscall, or not allowed to read it). */
static int
main_thread_in_nanosleep(pid_t pid)
{
    char path[64], line[256];
    snprintf(path, sizeof path, "/proc/%d/syscall", (int)pid);
    FILE *fp = fopen(path, "r");
    if (!fp)
        return -1;
    bool got = fgets(line, sizeof line, fp) != NULL;
    fclose(fp);
    if (!got)
        return -1;
    long nr;
    if (sscanf(line, "%ld", &nr) != 1)
        return 0; /* "running" */
#ifdef SYS_nanosleep
    if (nr == SYS_nanosleep)
        return 1;
#endif
    return nr == SYS_clock_nanosleep;
}

/* Whether the run has a file open whose name holds `part`. */
static bool
holds_open(pid_t pid, const char *part)
{
    char dir_path[64];
    snprintf(dir_path, sizeof dir_path, "/proc/%d/fd", (int)pid);
    DIR *d = opendir(dir_path);
    bool found = false;
    for (struct dirent *e; d && !found && (e = readdir(d));) {
        char link[384], target[4096];
        snprintf(link, sizeof link, "%s/%s", dir_path, e->d_name);
        ssize_t n = readlink(link, target, sizeof target - 1);
        if (n > 0) {
            target[n] = '\0';
            found = strstr(target, part) != NULL;
        }
    }
    if (d)
        closedir(d);
    return found;
}

/* Whether the run waits for its FIFO output's reader with all `expected` temporaries made: they
 * all exist and the main thread sleeps, which in these runs it does only between its tries to
 * open that FIFO (every 20 ms, until a reader comes or 10 s pass). Where /proc does not tell
 * what a thread is doing, holding none of them open (all written and held for the commit) has
 * to do. */
static bool
waits_for_fifo(pid_t pid, const char *dir, const char *tmp, int expected)
{
    if (count_temps(dir, tmp) < expected)
        return false;
    int sleeping = main_thread_in_nanosleep(pid);
    if (sleeping >= 0)
        return sleeping == 1;
    return !holds_open(pid, ".tmp-");
}

/* Waits until the run blocks on a FIFO output with no reader, holding all its `expected`
 * temporaries, signals it, and checks that it died of that signal leaving no temporary and no
 * output. */
static void
signal_run(int sig, char *const argv[], const char *dir, const char *tmp, int expected)
{
    pid_t pid = start(argv);
    int status = 0;
    bool exited = false, waiting = false;
    struct timespec poll_pause = {0, 2000000};
    /* Polled until it is there, for two minutes at most: a sanitized run on a loaded machine is
     * slow, and its FIFO waits 10 s for a reader once it is there. */
    for (int tries = 0;
         tries < 60000 && !exited && !(waiting = waits_for_fifo(pid, dir, tmp, expected));
         tries++) {
        exited = waitpid(pid, &status, WNOHANG) == pid;
        if (!exited)
            nanosleep(&poll_pause, NULL);
    }
    GPT_CHECK_MSG(waiting, "the run %s before it waited for its FIFO (signal %d, %d temporaries)",
                  exited ? "ended" : "took too long", sig, count_temps(dir, tmp));
    if (!exited) {
        kill(pid, waiting ? sig : SIGKILL);
        GPT_REQUIRE(waitpid(pid, &status, 0) == pid);
    }
    if (!waiting)
        return;
    GPT_CHECK_MSG(WIFSIGNALED(status) && WTERMSIG(status) == sig, "status %d", status);
    GPT_CHECK_MSG(count_temps(dir, tmp) == 0, "temporaries left after signal %d", sig);
}

/* Item 4: SIGINT, SIGTERM and SIGHUP during print and render. Each run's last output is a FIFO
 * nobody reads, so the run waits with all its temporaries made: a deterministic moment, which
 * signal_run sees before it signals (print: the ink map and the report; render: six frames and
 * the FIFO's PNG). */
GP_TEST(signals_leave_no_temporary)
{
    const char *in = photo("in.pfm", "sunset", 64, 32);
    char dir[1024], tmp[1024], fifo[1100], inks[1100], frames[1100];
    snprintf(dir, sizeof dir, "%s", gpt_tmp("out"));
    snprintf(tmp, sizeof tmp, "%s", gpt_tmp("tmp"));
    GPT_REQUIRE(mkdir(dir, 0755) == 0 && mkdir(tmp, 0755) == 0);
    setenv("TMPDIR", tmp, 1);
    snprintf(fifo, sizeof fifo, "%s/nobody.json", dir);
    GPT_REQUIRE(mkfifo(fifo, 0644) == 0);
    snprintf(inks, sizeof inks, "%s/c.tif", dir);
    snprintf(frames, sizeof frames, "%s/f%%d.png", dir);
    GPT_REQUIRE(gpt_clif("print '%s' -o '%s' --frames 6 --iterations 1 -q", in, gpt_tmp("c.tif")) ==
                0);
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
    for (int k = 0; k < 3; k++) {
        char *print_argv[] = {"glossprint", "print", (char *)in,     "-o", inks, "--report", fifo,
                              "--frames",   "6",     "--iterations", "1",  "-q", NULL};
        signal_run(sigs[k], print_argv, dir, tmp, 2);
        GPT_CHECK(!gpt_file_exists(inks));
        char fifo_png[1100];
        snprintf(fifo_png, sizeof fifo_png, "%s/nobody.png", dir);
        if (k == 0)
            GPT_REQUIRE(mkfifo(fifo_png, 0644) == 0);
        char *render_argv[] = {"glossprint", "render", (char *)gpt_tmp("c.tif"), "-o", frames, "-o",
                               fifo_png,     NULL};
        signal_run(sigs[k], render_argv, dir, tmp, 7);
        GPT_CHECK(!gpt_file_exists(gpt_tmp("out/f0.png")));
    }
    unsetenv("TMPDIR");
}

/* Item 4: a closed pipe is a write error (exit 3, one line), and the temporary is gone. */
GP_TEST(closed_pipe_leaves_no_temporary)
{
    const char *in = photo("in.pfm", "sunset", 256, 128);
    char tmp[1024], cmd[8192];
    snprintf(tmp, sizeof tmp, "%s", gpt_tmp("tmp"));
    GPT_REQUIRE(mkdir(tmp, 0755) == 0);
    snprintf(cmd, sizeof cmd,
             "(TMPDIR='%s' '%s' convert '%s' - --format pfm 2>'%s'; echo $? >'%s') | head -c 10 "
             ">/dev/null",
             tmp, GP_CLI_PATH, in, gpt_tmp("err.txt"), gpt_tmp("rc.txt"));
    GPT_REQUIRE(system(cmd) == 0);
    FILE *fp = fopen(gpt_tmp("rc.txt"), "r");
    int rc = -1;
    GPT_REQUIRE(fp && fscanf(fp, "%d", &rc) == 1);
    fclose(fp);
    GPT_CHECK_MSG(rc == 3, "exit %d", rc);
    GPT_CHECK(gpt_dir_count(tmp) == 0);
}

/* ---- outputs that are really written together ---- */

/* The sanitizer build's leak check cannot run under ptrace (strace) nor without /proc
 * ("LeakSanitizer has encountered a fatal error"): the commands these cases start run without
 * it; the rest of the sanitizers stay. */
static void
no_leak_check(void)
{
    const char *old = getenv("ASAN_OPTIONS");
    char opts[1024];
    snprintf(opts, sizeof opts, "%s%sdetect_leaks=0", old ? old : "", old && *old ? ":" : "");
    setenv("ASAN_OPTIONS", opts, 1);
}

/* Skips the case where strace cannot trace (no strace, or ptrace refused). */
static void
need_strace(void)
{
    if (system("strace -qq -o /dev/null true >/dev/null 2>&1") != 0)
        gpt_skip("strace cannot trace here");
    no_leak_check();
}

/* Runs `glossprint ARGS` under strace with `inject` on rename (e.g. "signal=SIGTERM:when=1");
 * returns the shell's status of it (128 + signal for a death by one). */
static int
traced(const char *inject, const char *args)
{
    char cmd[8192];
    snprintf(cmd, sizeof cmd,
             "strace -f -qq -o /dev/null -e trace=rename -e inject=rename:%s '%s' %s "
             ">/dev/null 2>&1",
             inject, GP_CLI_PATH, args);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* Whether the report records the digest of the ink map beside it. */
static bool
pair_matches(const char *inks, const char *json)
{
    gp_ctx *ctx = gpt_ctx();
    gp_report_info info = GP_REPORT_INFO_INIT;
    char sha[GP_SHA256_HEX_SIZE];
    bool ok = gp_report_read(ctx, json, &info) == GP_OK &&
              gp_file_sha256(ctx, inks, sha) == GP_OK && strcmp(sha, info.inkmap_sha256) == 0;
    gp_report_info_clear(ctx, &info);
    gpt_ctx_destroy(ctx);
    return ok;
}

/* SIGTERM injected at each rename of a commit (print: map and report; print --separate: map,
 * report, job and its report) ends the run once every rename is done: never the new map with the
 * old report. The old and new prints are of two photographs of two sizes. */
GP_TEST(signal_at_each_rename_keeps_the_pair)
{
    need_strace();
    const char *old_in = photo("old.pfm", "sunset", 32, 16);
    const char *new_in = photo("new.pfm", "city", 48, 24);
    char inks[1024], json[1024], job[1024], job_json[1024];
    snprintf(inks, sizeof inks, "%s", gpt_tmp("p.tif"));
    snprintf(json, sizeof json, "%s", gpt_tmp("p.json"));
    snprintf(job, sizeof job, "%s", gpt_tmp("job.pdf"));
    snprintf(job_json, sizeof job_json, "%s", gpt_tmp("job.json"));
    for (int k = 1; k <= 4; k++) {
        const bool sep = k > 2;
        GPT_REQUIRE(gpt_clif("print '%s' -o '%s' --frames 4 --iterations 1 -q %s%s%s", old_in, inks,
                             sep ? "--separate '" : "", sep ? job : "", sep ? "'" : "") == 0);
        struct stat job_before;
        if (sep)
            stamp(job, &job_before);
        char inject[64], args[4096];
        snprintf(inject, sizeof inject, "signal=SIGTERM:when=%d", k);
        snprintf(args, sizeof args, "print '%s' -o '%s' --frames 4 --iterations 1 -q %s%s%s",
                 new_in, inks, sep ? "--separate '" : "", sep ? job : "", sep ? "'" : "");
        int rc = traced(inject, args);
        GPT_CHECK_MSG(rc == 128 + SIGTERM, "rename %d: exit %d", k, rc);
        GPT_CHECK_MSG(pair_matches(inks, json), "rename %d: the map and its report differ", k);
        /* all four are the new run's: the job was replaced too */
        if (sep)
            GPT_CHECK_MSG(!unchanged(job, &job_before), "rename %d: the old job stayed", k);
        GPT_CHECK(gpt_clif("render '%s' -o '%s' -q", inks, gpt_tmp("f%d.png")) == 0);
        GPT_CHECK(gpt_dir_count_matching(gpt_tmpdir(), ".tmp-") == 0);
    }
}

/* SIGKILL cannot be held: between two renames it leaves the new map beside the old report (and
 * a temporary). Every reader sees it from the digest and refuses the pair, naming the report. */
GP_TEST(sigkill_between_renames_is_detected)
{
    need_strace();
    const char *old_in = photo("old.pfm", "sunset", 32, 16);
    const char *new_in = photo("new.pfm", "city", 48, 24);
    char inks[1024], json[1024], args[4096];
    snprintf(inks, sizeof inks, "%s", gpt_tmp("p.tif"));
    snprintf(json, sizeof json, "%s", gpt_tmp("p.json"));
    GPT_REQUIRE(gpt_clif("print '%s' -o '%s' --frames 4 --iterations 1 -q", old_in, inks) == 0);
    snprintf(args, sizeof args, "print '%s' -o '%s' --frames 4 --iterations 1 -q", new_in, inks);
    GPT_REQUIRE(traced("signal=SIGKILL:when=2", args) == 128 + SIGKILL);
    GPT_REQUIRE(!pair_matches(inks, json));
    const char *readers[4] = {"render '%s' -o '%s'", "report '%s' -o '%s'", NULL,
                              "separate '%s' -o '%s'"};
    const char *outs[4] = {gpt_tmp("f%d.png"), gpt_tmp("r.html"), NULL, gpt_tmp("job.pdf")};
    for (int i = 0; i < 4; i++) {
        int rc = i == 2 ? gpt_clif("eval '%s' --hdr '%s' --exposures '%s'", inks, new_in, json)
                        : gpt_clif(readers[i], inks, outs[i]);
        GPT_CHECK_MSG(rc == 2, "reader %d: exit %d", i, rc);
        GPT_CHECK_MSG(strstr(gpt_cli_stderr(), json) &&
                          strstr(gpt_cli_stderr(), "not written by one run"),
                      "reader %d: %s", i, gpt_cli_stderr());
    }
    GPT_CHECK(!gpt_file_exists(gpt_tmp("r.html")) && !gpt_file_exists(gpt_tmp("job.pdf")));
}

/* Two prints of two photographs to one name: the first is held for 2 s after its first rename
 * (strace), the second starts then and commits while it waits. Without a lock the second's pair
 * landed in between, and the first's report then came over it. */
GP_TEST(concurrent_prints_of_two_images_leave_a_pair)
{
    need_strace();
    const char *a_in = photo("a.pfm", "sunset", 32, 16);
    const char *b_in = photo("b.pfm", "city", 48, 24);
    char inks[1024], json[1024], cmd[8192];
    snprintf(inks, sizeof inks, "%s", gpt_tmp("p.tif"));
    snprintf(json, sizeof json, "%s", gpt_tmp("p.json"));
    GPT_REQUIRE(gpt_clif("print '%s' -o '%s' --frames 4 --iterations 1 -q", a_in, inks) == 0);
    struct stat before;
    stamp(inks, &before);
    snprintf(
        cmd, sizeof cmd,
        "strace -f -qq -o /dev/null -e trace=rename -e inject=rename:delay_exit=2000000:when=1 "
        "'%s' print '%s' -o '%s' --frames 4 --iterations 1 -q & "
        "while [ \"$(stat -c %%i '%s')\" = %llu ]; do sleep 0.01; done; "
        "'%s' print '%s' -o '%s' --frames 4 --iterations 1 -q; b=$?; wait $!; a=$?; "
        "[ $a = 0 ] && [ $b = 0 ]",
        GP_CLI_PATH, a_in, inks, inks, (unsigned long long)before.st_ino, GP_CLI_PATH, b_in, inks);
    GPT_CHECK(system(cmd) == 0);
    GPT_CHECK_MSG(pair_matches(inks, json), "the map and the report are of two runs");
    GPT_CHECK(gpt_clif("render '%s' -o '%s' -q", inks, gpt_tmp("f%d.png")) == 0);
}

/* A device or FIFO output is copied after the commit's renames, still under its held
 * signals: SIGTERM at the copy's first write (strace, on the FIFO alone) ends the run once the
 * reader has every byte (before, it had the first 64 KiB). A reader that takes nothing while a
 * signal waits does not keep the command alive: it ends within a few seconds. */
GP_TEST(signal_in_a_stream_copy_waits_for_its_end)
{
    need_strace();
    const char *in = photo("in.pfm", "city", 128, 64); /* 98 KiB of PFM: more than one pipe */
    char fifo[1024], ref[1024], got[1024], cmd[8192];
    snprintf(fifo, sizeof fifo, "%s", gpt_tmp("out.fifo"));
    snprintf(ref, sizeof ref, "%s", gpt_tmp("ref.pfm"));
    snprintf(got, sizeof got, "%s", gpt_tmp("got.pfm"));
    GPT_REQUIRE(mkfifo(fifo, 0644) == 0);
    GPT_REQUIRE(gpt_clif("convert '%s' '%s' --format pfm", in, ref) == 0);
    snprintf(cmd, sizeof cmd,
             "cat '%s' > '%s' & strace -f -qq -o /dev/null -P '%s' -e trace=write -e "
             "inject=write:signal=SIGTERM:when=1 '%s' convert '%s' '%s' --format pfm "
             ">/dev/null 2>&1; rc=$?; wait; exit $rc",
             fifo, got, fifo, GP_CLI_PATH, in, fifo);
    int st = system(cmd);
    GPT_CHECK_MSG(WIFEXITED(st) && WEXITSTATUS(st) == 128 + SIGTERM, "exit %d",
                  WIFEXITED(st) ? WEXITSTATUS(st) : -1);
    struct stat a, b;
    stamp(ref, &a);
    stamp(got, &b);
    GPT_CHECK_MSG(a.st_size == b.st_size && a.st_size > 65536, "the reader had %lld of %lld bytes",
                  (long long)b.st_size, (long long)a.st_size);
    /* a reader that opens the FIFO and never reads: SIGTERM still ends the run, with no
     * temporary left (the stream's is in $TMPDIR, here the case's folder) */
    snprintf(cmd, sizeof cmd,
             "TMPDIR='%s' '%s' convert '%s' '%s' --format pfm 2>/dev/null & pid=$!; exec 3<'%s'; "
             "sleep 0.5; "
             "t0=$(date +%%s); kill -TERM $pid; wait $pid; rc=$?; t1=$(date +%%s); exec 3<&-; "
             "[ $rc = %d ] && [ $((t1 - t0)) -le 4 ]",
             gpt_tmpdir(), GP_CLI_PATH, in, fifo, fifo, 128 + SIGTERM);
    GPT_CHECK(system(cmd) == 0);
    GPT_CHECK(gpt_dir_count_matching(gpt_tmpdir(), ".tmp-") == 0);
}

/* Where the file system has no flock (forced here: strace makes every flock fail with
 * ENOLCK, as an NFS mount without its lock daemon does) the commit goes on unlocked and says so,
 * naming the folder. */
GP_TEST(folder_that_cannot_be_locked_is_said)
{
    need_strace();
    const char *in = photo("in.pfm", "sunset", 32, 16);
    char err[1024], cmd[8192];
    snprintf(err, sizeof err, "%s", gpt_tmp("err.txt"));
    snprintf(cmd, sizeof cmd,
             "strace -f -qq -o /dev/null -e trace=flock -e inject=flock:error=ENOLCK '%s' print "
             "'%s' -o '%s' --frames 4 --iterations 1 2>'%s' >/dev/null || exit 10; grep -q "
             "'^glossprint: warning: .*cannot be locked (flock: No locks available)' '%s' || exit "
             "11; grep -qF '%s: its folder' '%s' || exit 12",
             GP_CLI_PATH, in, gpt_tmp("p.tif"), err, err, gpt_tmp("p.tif"), err);
    int st = system(cmd);
    GPT_CHECK_MSG(WIFEXITED(st) && WEXITSTATUS(st) == 0, "status %d", WEXITSTATUS(st));
    GPT_CHECK(pair_matches(gpt_tmp("p.tif"), gpt_tmp("p.json")));
    /* where flock works, nothing is said */
    GPT_CHECK(gpt_clif("print '%s' -o '%s' --frames 4 --iterations 1", in, gpt_tmp("p.tif")) == 0);
    GPT_CHECK(strstr(gpt_cli_stderr(), "locked") == NULL);
}

/* Started with stdin, stdout and stderr closed, print --separate's messages go
 * nowhere instead of into its outputs: the PDF passes qpdf and the pair renders. */
GP_TEST(closed_standard_streams_stay_out_of_outputs)
{
    if (system("qpdf --version >/dev/null 2>&1") != 0)
        gpt_skip("qpdf is not installed");
    /* this file has pixels to repair: a warning comes while the PDF is being written */
    const char *in = gpt_data("radiance/sunset.pfm");
    char cmd[8192];
    /* not quiet: the run warns and says what it wrote, on the stderr it does not have */
    snprintf(cmd, sizeof cmd,
             "'%s' print '%s' -o '%s' --separate '%s' --frames 4 --iterations 1 <&- >&- 2>&-",
             GP_CLI_PATH, in, gpt_tmp("c.tif"), gpt_tmp("job.pdf"));
    int st = system(cmd);
    GPT_CHECK_MSG(WIFEXITED(st) && WEXITSTATUS(st) == 0, "status %d", st);
    snprintf(cmd, sizeof cmd, "qpdf --check '%s' >/dev/null 2>&1", gpt_tmp("job.pdf"));
    GPT_CHECK_MSG(system(cmd) == 0, "qpdf finds %s damaged", gpt_tmp("job.pdf"));
    GPT_CHECK(gpt_clif("render '%s' -o '%s' -q", gpt_tmp("c.tif"), gpt_tmp("f%d.png")) == 0);
}

/* Without a readable /proc (a tmpfs over it, in a mount namespace of its own)
 * the umask still applies: under umask 077 an output is 0600, not 0644. */
GP_TEST(umask_applies_without_proc)
{
#ifdef __SANITIZE_ADDRESS__
    /* the sanitizers' runtime reads /proc at exit ("LeakSanitizer has encountered a fatal
     * error" even with detect_leaks=0): the Release build runs this case */
    gpt_skip("a sanitizer build cannot run without /proc");
#endif
    if (system("unshare -m sh -c 'mount -t tmpfs none /proc' >/dev/null 2>&1") != 0)
        gpt_skip("cannot mount over /proc in a mount namespace here");
    const char *in = photo("in.pfm", "sunset", 8, 4);
    char cmd[8192];
    snprintf(cmd, sizeof cmd,
             "unshare -m sh -c \"mount -t tmpfs none /proc && umask 077 && '%s' convert '%s' '%s' "
             "&& test ! -r /proc/self/status\"",
             GP_CLI_PATH, in, gpt_tmp("out.pfm"));
    GPT_REQUIRE(system(cmd) == 0);
    struct stat sb;
    GPT_REQUIRE(stat(gpt_tmp("out.pfm"), &sb) == 0);
    GPT_CHECK_MSG((sb.st_mode & 0777) == 0600, "mode %o", (unsigned)(sb.st_mode & 0777));
}

/* The huge-page restart runs this program only. Started by the loader
 * (`ld.so glossprint ...`), /proc/self/exe is the loader: the old restart printed the loader's
 * version, and with an argument ./probe ran ./probe. Started plainly it still restarts once. */
GP_TEST(restart_runs_only_this_program)
{
    static const char *const loaders[] = {"/lib64/ld-linux-x86-64.so.2",
                                          "/lib/ld-linux-aarch64.so.1", "/lib/ld-linux.so.2"};
    const char *loader = NULL;
    for (size_t i = 0; i < sizeof loaders / sizeof loaders[0] && !loader; i++)
        if (access(loaders[i], X_OK) == 0)
            loader = loaders[i];
    if (!loader)
        gpt_skip("no dynamic loader at a known path");
    const char *env = "env -u GLIBC_TUNABLES -u GLOSSPRINT_SMALL_PAGES -u GLOSSPRINT_STARTED_AGAIN";
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "%s '%s' '%s' --version >'%s' 2>&1", env, loader, GP_CLI_PATH,
             gpt_tmp("version.txt"));
    GPT_CHECK(system(cmd) == 0);
    FILE *fp = fopen(gpt_tmp("version.txt"), "r");
    char line[256] = "";
    GPT_REQUIRE(fp);
    GPT_CHECK(fgets(line, sizeof line, fp) != NULL);
    fclose(fp);
    GPT_CHECK_MSG(strncmp(line, "glossprint ", 11) == 0, "printed: %s", line);
    /* a program named as the argument is never run */
    const char *probe = gpt_tmp("probe");
    char script[2048];
    snprintf(script, sizeof script, "#!/bin/sh\ntouch '%s'\n", gpt_tmp("ran"));
    gpt_write_file(probe, script, strlen(script));
    GPT_REQUIRE(chmod(probe, 0755) == 0);
    snprintf(cmd, sizeof cmd, "cd '%s' && %s '%s' '%s' info ./probe >/dev/null 2>&1", gpt_tmpdir(),
             env, loader, GP_CLI_PATH);
    int st = system(cmd);
    GPT_CHECK_MSG(WIFEXITED(st) && WEXITSTATUS(st) == 2, "status %d", st);
    GPT_CHECK(!gpt_file_exists(gpt_tmp("ran")));
    if (system("strace -qq -o /dev/null true >/dev/null 2>&1") != 0)
        return;
    no_leak_check();
    /* plainly started: one restart (two execs); by the loader: none */
    for (int by_loader = 0; by_loader < 2; by_loader++) {
        snprintf(cmd, sizeof cmd,
                 "%s strace -f -qq -o '%s' -e trace=execve,execveat %s%s%s '%s' --version "
                 ">/dev/null 2>&1",
                 env, gpt_tmp("trace.txt"), by_loader ? "'" : "", by_loader ? loader : "",
                 by_loader ? "'" : "", GP_CLI_PATH);
        GPT_REQUIRE(system(cmd) == 0);
        fp = fopen(gpt_tmp("trace.txt"), "r");
        GPT_REQUIRE(fp);
        int execs = 0;
        while (fgets(line, sizeof line, fp))
            execs += strstr(line, "execve") != NULL;
        fclose(fp);
        GPT_CHECK_MSG(execs == (by_loader ? 1 : 2), "%s: %d execs", by_loader ? "loader" : "plain",
                      execs);
    }
}

/* ---- messages, long names, links ---- */

/* Item 10: a separation whose commit fails (a rename refused, injected with strace) prints the
 * error alone, never first the line that says the job was written, for separate and for print
 * --separate. */
GP_TEST(failed_commit_prints_no_summary)
{
    need_strace();
    const char *in = photo("in.pfm", "sunset", 32, 16);
    char inks[1024], job[1024], err[1024];
    snprintf(inks, sizeof inks, "%s", gpt_tmp("p.tif"));
    snprintf(job, sizeof job, "%s", gpt_tmp("job.pdf"));
    snprintf(err, sizeof err, "%s", gpt_tmp("err.txt"));
    GPT_REQUIRE(gpt_clif("print '%s' -o '%s' --frames 4 --iterations 1 -q", in, inks) == 0);
    const char *commands[2][2] = {{"separate", ""}, {"print", "--frames 4 --iterations 1"}};
    for (int k = 0; k < 2; k++) {
        char cmd[8192];
        if (k == 0)
            snprintf(cmd, sizeof cmd,
                     "strace -f -qq -o /dev/null -e trace=rename -e inject=rename:error=EIO:when=1 "
                     "'%s' separate '%s' -o '%s' 2>'%s'",
                     GP_CLI_PATH, inks, job, err);
        else
            snprintf(cmd, sizeof cmd,
                     "strace -f -qq -o /dev/null -e trace=rename -e inject=rename:error=EIO:when=3 "
                     "'%s' print '%s' -o '%s' %s --separate '%s' 2>'%s'",
                     GP_CLI_PATH, in, inks, commands[k][1], job, err);
        int st = system(cmd);
        int rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
        FILE *fp = fopen(err, "rb");
        GPT_REQUIRE(fp);
        char text[8192];
        size_t n = fread(text, 1, sizeof text - 1, fp);
        fclose(fp);
        text[n] = '\0';
        GPT_CHECK_MSG(rc == 3, "%s: exit %d: %s", commands[k][0], rc, text);
        GPT_CHECK_MSG(strstr(text, "cannot rename") != NULL, "%s: %s", commands[k][0], text);
        GPT_CHECK_MSG(strstr(text, "PDF/X-4") == NULL, "%s printed a summary first: %s",
                      commands[k][0], text);
        GPT_CHECK(!gpt_file_exists(job));
    }
}

/* Item 10: --separate "" is a usage error about --separate, not about the input image. */
GP_TEST(empty_separate_names_the_option)
{
    const char *in = photo("in.pfm", "sunset", 32, 16);
    int rc = gpt_clif("print '%s' -o '%s' --frames 4 --iterations 1 -q --separate ''", in,
                      gpt_tmp("p.tif"));
    GPT_CHECK_MSG(rc == 1, "exit %d: %s", rc, gpt_cli_stderr());
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), "--separate") && !strstr(gpt_cli_stderr(), "in.pfm"),
                  "%s", gpt_cli_stderr());
}

/* Item 10: ESC, BEL and other control bytes of a file name reach the terminal as \xHH, in the
 * library's messages and the command's own. */
GP_TEST(control_bytes_in_names_are_escaped)
{
    char name[1024];
    snprintf(name, sizeof name, "%s", gpt_tmp("a\033[31mb\007c.pfm"));
    int rc = gpt_clif("info '%s'", name);
    const char *err = gpt_cli_stderr();
    GPT_CHECK_MSG(rc == 3, "exit %d", rc);
    GPT_CHECK_MSG(strstr(err, "a\\x1b[31mb\\x07c.pfm") != NULL, "%s", err);
    GPT_CHECK(strchr(err, '\033') == NULL && strchr(err, '\007') == NULL);
    const char *in = photo("in.pfm", "sunset", 8, 4);
    rc = gpt_clif("convert '%s' '%s'", in, gpt_tmp("x\033y.bmpx"));
    err = gpt_cli_stderr();
    GPT_CHECK_MSG(rc == 1, "exit %d", rc);
    GPT_CHECK_MSG(strstr(err, "x\\x1by.bmpx") != NULL && strchr(err, '\033') == NULL, "%s", err);
}

/* Item 10: a file name that is not UTF-8 is written into the report as U+FFFD, so that the
 * report stays JSON (RFC 8259 text is UTF-8). */
GP_TEST(invalid_utf8_name_in_report_is_escaped)
{
    const char *in = photo("in.pfm", "sunset", 16, 8);
    char inks[1024], json[1024];
    snprintf(inks, sizeof inks, "%s", gpt_tmp("x\377\303\251y.tif"));
    snprintf(json, sizeof json, "%s", gpt_tmp("x\377\303\251y.json"));
    int rc = gpt_clif("print '%s' -o '%s' --frames 4 --iterations 1 -q", in, inks);
    GPT_REQUIRE(rc == 0);
    FILE *fp = fopen(json, "rb");
    GPT_REQUIRE(fp);
    static char text[1 << 20];
    size_t n = fread(text, 1, sizeof text - 1, fp);
    fclose(fp);
    text[n] = '\0';
    GPT_CHECK(memchr(text, 0377, n) == NULL);
    GPT_CHECK_MSG(strstr(text, "x\\ufffd\303\251y.tif") != NULL, "no escaped name in %s", json);
    /* and it still reads as the ink map's report */
    rc = gpt_clif("render '%s' -o '%s' --frame 0 -q", inks, gpt_tmp("f.png"));
    GPT_CHECK_MSG(rc == 0, "render: exit %d: %s", rc, gpt_cli_stderr());
}

/* Item 10: an output path too long for the system is a usage error (exit 1). */
GP_TEST(overlong_output_path_is_usage)
{
    const char *in = photo("in.pfm", "sunset", 8, 4);
    static char name[6000];
    size_t n = (size_t)snprintf(name, sizeof name, "%s/", gpt_tmpdir());
    memset(name + n, 'a', 5000);
    snprintf(name + n + 5000, sizeof name - n - 5000, ".pfm");
    int rc = gpt_clif("convert '%s' '%s'", in, name);
    GPT_CHECK_MSG(rc == 1, "exit %d: %s", rc, gpt_cli_stderr());
    GPT_CHECK(strstr(gpt_cli_stderr(), "too long") != NULL);
}

/* Item 10: report of a FIFO says it is one (it is read by seeking), not that it is missing. */
GP_TEST(fifo_input_is_named_as_such)
{
    const char *fifo = gpt_tmp("in.fifo");
    GPT_REQUIRE(mkfifo(fifo, 0600) == 0);
    int rc = gpt_clif("report '%s' -o '%s'", fifo, gpt_tmp("r.html"));
    GPT_CHECK_MSG(rc == 2, "exit %d: %s", rc, gpt_cli_stderr());
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), "in.fifo: is a FIFO") != NULL, "%s", gpt_cli_stderr());
}

/* Item 11: a legal file name of 245 bytes is written: its temporary's name stays within 255. */
GP_TEST(long_legal_name_is_written)
{
    const char *in = photo("in.pfm", "sunset", 8, 4);
    char base[300];
    memset(base, 'b', 241);
    snprintf(base + 241, sizeof base - 241, ".pfm");
    char path[2048];
    snprintf(path, sizeof path, "%s", gpt_tmp(base));
    int rc = gpt_clif("convert '%s' '%s' -q", in, path);
    GPT_CHECK_MSG(rc == 0, "exit %d: %s", rc, gpt_cli_stderr());
    GPT_CHECK(gpt_file_exists(path));
    GPT_CHECK(gpt_dir_count_matching(gpt_tmpdir(), ".tmp-") == 0);
}

/* Item 11: only regular files are replaced: a dangling or looping symbolic link as the output
 * is refused (exit 3) and stays a link. */
GP_TEST(dangling_or_looping_link_output_is_refused)
{
    const char *in = photo("in.pfm", "sunset", 8, 4);
    char dangling[1024], loop1[1024], loop2[1024];
    snprintf(dangling, sizeof dangling, "%s", gpt_tmp("dangling.pfm"));
    snprintf(loop1, sizeof loop1, "%s", gpt_tmp("loop1.pfm"));
    snprintf(loop2, sizeof loop2, "%s", gpt_tmp("loop2.pfm"));
    GPT_REQUIRE(symlink("missing/x.pfm", dangling) == 0);
    GPT_REQUIRE(symlink("loop2.pfm", loop1) == 0 && symlink("loop1.pfm", loop2) == 0);
    const char *links[2] = {dangling, loop1};
    const char *says[2] = {"symbolic link to a missing file", "symbolic link that loops"};
    for (int k = 0; k < 2; k++) {
        int rc = gpt_clif("convert '%s' '%s' -q", in, links[k]);
        GPT_CHECK_MSG(rc == 3, "exit %d: %s", rc, gpt_cli_stderr());
        GPT_CHECK_MSG(strstr(gpt_cli_stderr(), says[k]) != NULL, "%s", gpt_cli_stderr());
        struct stat sb;
        GPT_CHECK(lstat(links[k], &sb) == 0 && S_ISLNK(sb.st_mode));
    }
    GPT_CHECK(gpt_dir_count_matching(gpt_tmpdir(), ".tmp-") == 0);
}

GP_TEST_MAIN(GPT_CASE(device_is_written_not_replaced), GPT_CASE(fifo_output_is_written_into),
             GPT_CASE(no_output_replaces_an_input), GPT_CASE(outputs_of_a_run_appear_together),
             GPT_CASE(full_disk_leaves_the_old_pair), GPT_CASE(signals_leave_no_temporary),
             GPT_CASE(closed_pipe_leaves_no_temporary),
             GPT_CASE(signal_at_each_rename_keeps_the_pair),
             GPT_CASE(sigkill_between_renames_is_detected),
             GPT_CASE(concurrent_prints_of_two_images_leave_a_pair),
             GPT_CASE(signal_in_a_stream_copy_waits_for_its_end),
             GPT_CASE(folder_that_cannot_be_locked_is_said),
             GPT_CASE(closed_standard_streams_stay_out_of_outputs),
             GPT_CASE(umask_applies_without_proc), GPT_CASE(restart_runs_only_this_program),
             GPT_CASE(failed_commit_prints_no_summary), GPT_CASE(empty_separate_names_the_option),
             GPT_CASE(control_bytes_in_names_are_escaped),
             GPT_CASE(invalid_utf8_name_in_report_is_escaped),
             GPT_CASE(overlong_output_path_is_usage), GPT_CASE(fifo_input_is_named_as_such),
             GPT_CASE(long_legal_name_is_written),
             GPT_CASE(dangling_or_looping_link_output_is_refused))
