/* ridefrf — status codes shared by every module. */
#ifndef RIDEFRF_STATUS_H
#define RIDEFRF_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    RF_OK = 0,       /* success */
    RF_EINVAL,       /* invalid argument (NULL, size out of range, bad name) */
    RF_ENOMEM,       /* allocation failed or size would overflow */
    RF_EIO,          /* a file could not be opened or read */
    RF_EPARSE,       /* malformed input text; the caller's buffer says where */
    RF_ESINGULAR,    /* exactly singular matrix (undamped system at resonance) */
    RF_EILLCOND,     /* solved, but the matrix is near-singular: digits lost */
    RF_ENOCONV,      /* an iteration did not converge */
    RF_ERANGE        /* result not representable (overflow) */
} rf_status;

/* A static, human-readable description of the code; never NULL. */
const char *rf_strerror(rf_status s);

#ifdef __cplusplus
}
#endif

#endif
