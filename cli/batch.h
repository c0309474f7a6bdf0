/*
 * batch.h -- `ftmd batch [--threads N] [--resume OUT] [FILE]`: a batch
 * study.
 *
 * Reads NDJSON from FILE (or stdin), one {"endpoint", "request"} object a
 * line (api/batch.h), and writes one {"status", "body"} line per non-blank
 * input line, in input order, answering up to N lines at once (default:
 * every online core); with --resume OUT, appended to OUT instead, the
 * lines whose ids OUT answers skipped (resume.h).  A progress line goes
 * to stderr when it is a terminal.  Exit status: 0 every line answered 200, 1 some line refused
 * (its problem is its answer line), 2 usage or I/O error.
 */
#ifndef FTMD_CLI_BATCH_H
#define FTMD_CLI_BATCH_H

/* argv[0] is the first argument after "batch"; threads, the default of
 * --threads, is the machine's online cores. */
int cli_batch(int argc, char **argv, unsigned threads);

#endif
