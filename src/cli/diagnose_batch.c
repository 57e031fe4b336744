/* ridefrf diagnose --batch — the diagnoses of a list, one a line, run in
 * contiguous shards whose outputs concatenate to the whole list's
 * (doc/interface.md §12.3). */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "cli.h"
#include "diagnose_batch.h"
#include "ridefrf/json.h"
#include "ridefrf/sweep.h"

/* The longest line of a list (64 DATA paths of 1000 bytes fit). */
#define BATCH_LINE_MAX 65536

typedef struct {
    size_t line;   /* in the list, from 1 */
    char *text;    /* the line, cut into its words */
    char **argv;   /* the verb, the command line's options, the line's words, NULL */
    int argc, nopt;   /* argv[1 .. 1 + nopt) are the command line's options */
} batch_case;

typedef struct {
    const char *path;
    batch_case *c;
    size_t n, cap;
} batch_list;

static int blank(char ch) { return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n'; }

/* Appends the case of list line lineno (nothing for a blank or comment line). */
static int add_case(batch_list *l, const char *line, size_t lineno, char *const *opts, int nopt)
{
    char *text = strdup(line), *p;
    char **argv = malloc(((size_t)nopt + (strlen(line) + 1) / 2 + 1) * sizeof *argv);
    int n = 0;
    if (text && argv && l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 16;
        batch_case *g = realloc(l->c, cap * sizeof *g);
        if (g) {
            l->c = g;
            l->cap = cap;
        }
    }
    if (!text || !argv || l->n == l->cap) {
        free(text);
        free(argv);
        return cli_fail("diagnose", "out of memory");
    }
    while (n < nopt) { argv[n] = opts[n]; n++; }
    for (p = text; *p;) {   /* a word starting with '#' comments out the rest */
        while (blank(*p)) p++;
        if (!*p || *p == '#') break;
        argv[n++] = p;
        while (*p && !blank(*p)) p++;
        if (*p) *p++ = '\0';
    }
    argv[n] = NULL;
    if (n == nopt) {
        free(text);
        free(argv);
        return 0;
    }
    l->c[l->n++] = (batch_case){lineno, text, argv, n, nopt - 1};
    return 0;
}

/* Reads the list's cases, each argv opts[0..nopt) followed by its words. */
static int read_list(batch_list *l, char *const *opts, int nopt)
{
    FILE *f;
    char *buf;
    size_t lineno = 0;
    int r = 0;
    errno = 0;
    if (!(f = fopen(l->path, "r")))
        return cli_fail("diagnose", "--batch %s: cannot open: %s", l->path,
                        strerror(errno ? errno : ENOENT));
    if (!(buf = malloc(BATCH_LINE_MAX + 2))) {
        fclose(f);
        return cli_fail("diagnose", "out of memory");
    }
    while (r == 0 && fgets(buf, BATCH_LINE_MAX + 2, f)) {
        size_t len = strlen(buf);
        lineno++;
        if (len > BATCH_LINE_MAX && buf[len - 1] != '\n')
            r = cli_fail("diagnose", "%s:%zu: line longer than %d bytes", l->path, lineno,
                         BATCH_LINE_MAX);
        else
            r = add_case(l, buf, lineno, opts, nopt);
    }
    if (r == 0 && ferror(f)) r = cli_fail("diagnose", "%s: read error", l->path);
    if (r == 0 && l->n == 0)
        r = cli_fail("diagnose", "%s: no diagnoses (every line blank or a comment)", l->path);
    fclose(f);
    free(buf);
    return r;
}

/* Runs case c to stage with file descriptor fd (stdout or stderr) sent to a
 * temporary file, returned rewound in *cap (NULL when none could be made);
 * returns the case's exit status. */
static int run_captured(const batch_case *c, cli_diag_stage stage, int fd, FILE **cap)
{
    FILE *stream = fd == STDOUT_FILENO ? stdout : stderr;
    int saved, rc;
    fflush(stream);
    *cap = cli_tmpfile();
    saved = *cap ? dup(fd) : -1;
    if (saved < 0 || dup2(fileno(*cap), fd) < 0) {
        if (saved >= 0) close(saved);
        if (*cap) fclose(*cap);
        *cap = NULL;
        return cli_fail("diagnose", "--batch: cannot make a temporary file");
    }
    rc = cli_diagnose_case(c->argc, c->argv, stage);
    fflush(stream);
    dup2(saved, fd);
    close(saved);
    rewind(*cap);
    return rc;
}

/* A word of a line that only the command line may give. */
static const char *batch_only(const batch_case *c)
{
    static const char *const only[] = {"--batch", "--shard", "--json", "--help"};
    for (int i = 1 + c->nopt; i < c->argc; i++)
        for (size_t k = 0; k < sizeof only / sizeof only[0]; k++) {
            size_t n = strlen(only[k]);
            if (strncmp(c->argv[i], only[k], n) == 0 &&
                (c->argv[i][n] == '\0' || c->argv[i][n] == '='))
                return only[k];
        }
    return NULL;
}

/* Every case parsed, its model loaded and its data read before any runs;
 * each bad line's messages as "LIST:LINE: ...". Returns 0 or 2. */
static int check_list(const batch_list *l)
{
    static const char pre[] = "ridefrf diagnose: ";
    int bad = 0;
    for (size_t k = 0; k < l->n; k++) {
        const batch_case *c = &l->c[k];
        const char *only = batch_only(c);
        char msg[2048];
        FILE *cap;
        if (only) {
            fprintf(stderr, "%s%s:%zu: %s applies to the whole batch: give it on the command "
                    "line\n", pre, l->path, c->line, only);
            bad = 1;
            continue;
        }
        if (run_captured(c, CLI_DIAG_CHECK, STDERR_FILENO, &cap) == 0 || !cap) {
            if (cap) fclose(cap);
            bad |= !cap;
            continue;
        }
        bad = 1;
        while (fgets(msg, sizeof msg, cap)) {
            const char *t = strncmp(msg, pre, sizeof pre - 1) ? msg : msg + sizeof pre - 1;
            fprintf(stderr, "%s%s:%zu: %s%s", pre, l->path, c->line, t,
                    strchr(t, '\n') ? "" : "\n");
        }
        fclose(cap);
    }
    return bad ? CLI_EXIT_USAGE : 0;
}

/* Copies rf_json's indented JSON from in to out on one line, ", " between
 * members (no raw newline can be inside a JSON string), without its opening
 * brace when skip_open. */
static void put_compact(FILE *in, FILE *out, int skip_open)
{
    int ch, nl = 0, last = 0;
    while ((ch = getc(in)) != EOF) {
        if (skip_open && ch == '{') { skip_open = 0; continue; }
        if (ch == '\n') { nl = 1; continue; }
        if (nl && ch == ' ') continue;
        if (nl && last == ',') putc(' ', out);
        nl = 0;
        putc(last = ch, out);
    }
}

/* Case k's record: a JSON line {"batch": {...}, the diagnosis's keys}, or a
 * "# case" line and the report; status the case's exit status. */
static int put_case(const batch_list *l, size_t k, int status, FILE *out, int json)
{
    const batch_case *c = &l->c[k];
    int i = 1 + c->nopt;
    if (json) {
        FILE *meta = cli_tmpfile();
        rf_json j;
        if (!meta) return cli_fail("diagnose", "--batch: cannot make a temporary file");
        rf_json_init(&j, meta);
        rf_json_begin_object(&j);
        rf_json_key(&j, "case"); rf_json_number(&j, (double)(k + 1));
        rf_json_key(&j, "list"); rf_json_string(&j, l->path);
        rf_json_key(&j, "line"); rf_json_number(&j, (double)c->line);
        rf_json_key(&j, "args");
        rf_json_begin_array(&j);
        for (; i < c->argc; i++) rf_json_string(&j, c->argv[i]);
        rf_json_end_array(&j);
        rf_json_key(&j, "status"); rf_json_number(&j, status);
        rf_json_end_object(&j);
        rf_json_finish(&j);
        rewind(meta);
        fputs("{\"batch\": ", stdout);
        put_compact(meta, stdout, 0);
        fclose(meta);
        if (status == 0) fputs(", ", stdout);
        if (status == 0) put_compact(out, stdout, 1);
        else putchar('}');
        putchar('\n');
        return 0;
    }
    if (k) putchar('\n');
    printf("# case %zu (%s line %zu):", k + 1, l->path, c->line);
    for (; i < c->argc; i++) printf(" %s", c->argv[i]);
    putchar('\n');
    if (status == 0) {
        char buf[4096];
        size_t n;
        while ((n = fread(buf, 1, sizeof buf, out)) > 0) fwrite(buf, 1, n, stdout);
    } else {
        printf("# case %zu failed with exit status %d (the message is on stderr)\n", k + 1,
               status);
    }
    return 0;
}

/* Runs cases [begin, end), each case's output written once it is complete;
 * returns the first failed case's exit status, 0 when none failed. */
static int run_cases(const batch_list *l, size_t begin, size_t end, int json)
{
    int tty = isatty(STDERR_FILENO), first = 0;
    for (size_t k = begin; k < end; k++) {
        const batch_case *c = &l->c[k];
        FILE *out;
        int rc;
        if (tty)
            fprintf(stderr, "ridefrf diagnose: case %zu of %zu (%s line %zu)\n", k + 1, l->n,
                    l->path, c->line);
        rc = run_captured(c, CLI_DIAG_RUN, STDOUT_FILENO, &out);
        if (!out) return rc;
        if (put_case(l, k, rc, out, json) != 0 && !rc) rc = CLI_EXIT_USAGE;
        fclose(out);
        if (rc) {
            fprintf(stderr, "ridefrf diagnose: %s:%zu: case %zu failed\n", l->path, c->line,
                    k + 1);
            if (!first) first = rc;
        }
    }
    if (fflush(stdout) != 0) return cli_fail("diagnose", "write error on stdout");
    return first;
}

int cli_diagnose_batch(int argc, char **argv)
{
    cli_args a = {argc, 1, argv, "diagnose"};
    const char *shard_text = NULL;
    char **opts = malloc((size_t)argc * sizeof *opts), err[512];
    batch_list l = {NULL, NULL, 0, 0};
    size_t shard = 1, nshard = 1, begin = 0, end = 0, k;
    int nopt = 1, json = 0, help = 0, r;
    if (!opts) return cli_fail("diagnose", "out of memory");
    opts[0] = argv[0];
    while (a.i < argc) {   /* --batch and --shard here; the rest goes to every case */
        if ((r = cli_opt(&a, "--batch", 1, &l.path)) || (r = cli_opt(&a, "--shard", 1, &shard_text))) {
            if (r < 0) { free(opts); return CLI_EXIT_USAGE; }
            continue;
        }
        json |= strcmp(argv[a.i], "--json") == 0;
        help |= strcmp(argv[a.i], "--help") == 0;
        opts[nopt++] = argv[a.i++];
    }
    if ((r = cli_diagnose_case(nopt, opts, CLI_DIAG_ARGS)) != 0 || help) {
        /* a bad option, or --help shown */
    } else if (shard_text &&
               rf_sweep_shard_parse(shard_text, &shard, &nshard, err, sizeof err) != RF_OK) {
        r = cli_fail("diagnose", "%s", err);
    } else if ((r = read_list(&l, opts, nopt)) == 0 && (r = check_list(&l)) == 0) {
        if (l.c && rf_sweep_shard(l.n, shard, nshard, &begin, &end) == RF_OK)
            r = run_cases(&l, begin, end, json);
    }
    for (k = 0; k < l.n; k++) {
        free(l.c[k].text);
        free(l.c[k].argv);
    }
    free(l.c);
    free(opts);
    return r;
}
