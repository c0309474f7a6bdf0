/*
 * resume.h -- `ftmd batch --resume FILE`: a study that stopped goes on.
 *
 * FILE holds the answer lines of earlier runs (NDJSON, as `ftmd batch`
 * writes them).  The ids it answers are read first (a line answered 503,
 * the server busy, is no answer: docs/api.md "Batches"); input lines with
 * one of those ids are skipped, and the new answer lines are appended to
 * FILE, each flushed as it is written.  A last line cut short by a stop is
 * cut off first; any other line that is not an answer line is an error.
 * Input lines without an id cannot be told apart and are always answered.
 */
#ifndef FTMD_CLI_RESUME_H
#define FTMD_CLI_RESUME_H

#include <stddef.h>
#include <stdio.h>

/* The ids already answered, as the api writes them (batch_line.h), sorted. */
typedef struct {
    char **ids;
    size_t count;
} cli_answered;

/* Reads path's answers into *done and opens it for appending (created when
 * missing): the stream, or NULL after a message on stderr. */
FILE *cli_resume_open(const char *path, cli_answered *done);

/* 1 when the batch line (length bytes) has an id done holds. */
int cli_answered_has(const cli_answered *done, const char *line,
                     size_t length);

void cli_answered_free(cli_answered *done);

#endif
