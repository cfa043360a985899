/* What the generated variable table (model_config.c, written by the build
 * from the same Python table as the pythonfmu FMU's) says of a variable. */
#ifndef ROTORBEARING_VARIABLES_H
#define ROTORBEARING_VARIABLES_H

/* CAUSALITY_NONE: a row of the table that is no scalar variable (its value reference is FMI 3.0's array's or
 * time's, or was never given): its name is NULL */
enum { CAUSALITY_PARAMETER, CAUSALITY_INPUT, CAUSALITY_OUTPUT, CAUSALITY_CALCULATED_PARAMETER, CAUSALITY_NONE };
/* FMI 3.0 type of a variable: Float64, or an integer type */
enum { TYPE_FLOAT64, TYPE_INT32, TYPE_UINT64 };

typedef struct {
    const char *name;       /* NULL: no scalar variable has this value reference */
    int integer;            /* Integer (FMI 2.0) / Int32 or UInt64 (FMI 3.0), else Real / Float64 */
    int fmi3_type;
    int causality;
    int structural;         /* FMI 3.0 structural parameter */
    double start;
    int checked;            /* the range below applies: inputs when set, parameters at initialization */
    double lo, hi;
    int lo_inclusive, hi_inclusive;
    const char *unit;
} VariableInfo;

#endif
