/* ridefrf CLI — diagnose --batch: the diagnoses of a list, in shards
 * (diagnose_batch.c). */
#ifndef RIDEFRF_CLI_DIAGNOSE_BATCH_H
#define RIDEFRF_CLI_DIAGNOSE_BATCH_H

/* How far cli_diagnose_case takes one diagnose command line (argv[0] the
 * verb): CLI_DIAG_ARGS parses the options --batch gives every case (and
 * refuses a MODEL, DATA or a file of one case among them); CLI_DIAG_CHECK
 * parses, loads the model and reads the data, and stops before the
 * diagnosis; CLI_DIAG_RUN diagnoses. Returns the exit status (messages
 * printed). */
typedef enum { CLI_DIAG_ARGS, CLI_DIAG_CHECK, CLI_DIAG_RUN } cli_diag_stage;
int cli_diagnose_case(int argc, char **argv, cli_diag_stage stage);

/* ridefrf diagnose --batch LIST [--shard i/n] [OPTIONS] (doc/interface.md
 * §12.3); argv as for cli_diagnose. */
int cli_diagnose_batch(int argc, char **argv);

#endif
