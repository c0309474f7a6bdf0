/* `ftmd batch --resume FILE`: the ids FILE answers, skipped (resume.h). */
#include <errno.h>
#include <jansson.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>

#include "batch_line.h"
#include "resume.h"

/* The id of a batch line or of an answer line, as the api writes it ("" for
 * none): fapi_batch_parse reads the id first and keeps it when it refuses
 * the rest (an answer line has no endpoint), as batch_line.h says. */
static void id_of(const char *line, size_t length, char id[FAPI_BATCH_ID_MAX + 1])
{
    fapi_batch_item item;
    fapi_answer refusal = {0};
    int parsed = fapi_batch_parse(line, length, &item, &refusal) == 0;
    memcpy(id, item.id, sizeof item.id);
    if (parsed)
        fapi_batch_item_free(&item);
    fapi_answer_free(&refusal);
}

/* An answer line's status, or -1 when the line is not one. */
static int status_of(const char *line, size_t length)
{
    json_t *root = json_loadb(line, length, 0, NULL);
    json_t *status = json_object_get(root, "status");
    int s = json_is_integer(status) && json_object_get(root, "body")
                ? (int)json_integer_value(status)
                : -1;
    json_decref(root);
    return s;
}

static int add(cli_answered *done, const char *id)
{
    char **more = realloc(done->ids, (done->count + 1) * sizeof *more);
    if (!more)
        return -1;
    done->ids = more;
    if (!(done->ids[done->count] = strdup(id)))
        return -1;
    done->count++;
    return 0;
}

static int by_text(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Reads the answer lines of in into done; the offset after the last
 * complete line in *good.  0, or -1 after a message. */
static int read_answers(FILE *in, const char *path, cli_answered *done,
                        off_t *good)
{
    char *line = NULL, id[FAPI_BATCH_ID_MAX + 1];
    size_t cap = 0, number = 0;
    ssize_t n;
    int rc = 0;
    *good = 0;
    while (rc == 0 && (n = getline(&line, &cap, in)) > 0) {
        number++;
        if (line[n - 1] != '\n')
            break; /* cut short by a stop: dropped */
        int status = status_of(line, (size_t)n);
        if (status < 0) {
            fprintf(stderr, "ftmd batch: %s:%zu is not an answer line\n",
                    path, number);
            rc = -1;
        } else if (status != 503) {
            id_of(line, (size_t)n, id);
            if (*id && add(done, id)) {
                fprintf(stderr, "ftmd batch: out of memory\n");
                rc = -1;
            }
        }
        *good += n;
    }
    free(line);
    if (rc == 0 && ferror(in)) {
        fprintf(stderr, "ftmd batch: cannot read %s: %s\n", path,
                strerror(errno));
        rc = -1;
    }
    if (done->count) /* qsort of none would be handed a null array */
        qsort(done->ids, done->count, sizeof *done->ids, by_text);
    return rc;
}

FILE *cli_resume_open(const char *path, cli_answered *done)
{
    off_t good = 0;
    FILE *in = fopen(path, "r+b");
    *done = (cli_answered){0};
    if (!in && errno != ENOENT) {
        fprintf(stderr, "ftmd batch: cannot open %s: %s\n", path,
                strerror(errno));
        return NULL;
    }
    if (in) {
        int rc = read_answers(in, path, done, &good);
        if (rc == 0 && ftruncate(fileno(in), good) != 0) {
            fprintf(stderr, "ftmd batch: cannot cut %s: %s\n", path,
                    strerror(errno));
            rc = -1;
        }
        fclose(in);
        if (rc) {
            cli_answered_free(done);
            return NULL;
        }
    }
    FILE *out = fopen(path, "ab");
    if (!out)
        fprintf(stderr, "ftmd batch: cannot open %s: %s\n", path,
                strerror(errno));
    else
        setvbuf(out, NULL, _IOLBF, 0); /* each answer line as it comes */
    return out;
}

int cli_answered_has(const cli_answered *done, const char *line,
                     size_t length)
{
    char id[FAPI_BATCH_ID_MAX + 1], *key = id;
    if (!done->count)
        return 0;
    id_of(line, length, id);
    return *id && bsearch(&key, done->ids, done->count, sizeof *done->ids,
                          by_text) != NULL;
}

void cli_answered_free(cli_answered *done)
{
    for (size_t i = 0; i < done->count; i++)
        free(done->ids[i]);
    free(done->ids);
    *done = (cli_answered){0};
}
