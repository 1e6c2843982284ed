/*
 * skc_validate.h - refuse a model that would not make a valid pack.
 */
#ifndef SKC_VALIDATE_H
#define SKC_VALIDATE_H

#include "skc_log.h"
#include "skc_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* 0 when model may be written; else -1 after one error per broken rule,
 * each naming the joint, mesh, material, texture, clip or meta entry. file
 * is the name messages carry (NULL for none). */
int skc_validate(const skc_model *model, const char *file, skc_logger *log);

#ifdef __cplusplus
}
#endif

#endif /* SKC_VALIDATE_H */
