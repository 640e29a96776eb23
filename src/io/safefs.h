/* safefs.h - the file-system primitives every bpsim writer uses (docs/reliability.md §1):
 *
 *   - output directories are opened once and every later name is resolved against the
 *     directory's descriptor (openat / renameat / unlinkat), so paths are never built
 *     into fixed buffers and a rename stays inside the directory that was checked;
 *   - the directory the user names (-o DIR) may itself be a symbolic link (their choice),
 *     but the subdirectories bpsim creates inside it (points/, histories/pNNNNNNNN/, the
 *     variants of compare) are opened with O_NOFOLLOW: bpsim never follows a link at a
 *     name it owns;
 *   - temporaries are created with O_CREAT|O_EXCL|O_NOFOLLOW under a name with a random
 *     part, so a file or link planted at a predictable name is never opened or written
 *     through (the creation retries with another random part);
 *   - the temporary names follow one grammar, ".NAME.HOST.PID.RRRRRRRR.tmp", which the
 *     orphan clean-up matches exactly (bp_fs_is_temp_name): user files that merely look
 *     like temporaries are never removed. */
#ifndef BPSIM_SAFEFS_H
#define BPSIM_SAFEFS_H

#include <stddef.h>

/* Longest file name bpsim creates (a temporary of its longest output name), with NUL. */
#define BP_FS_NAME_MAX 160

/* A path for a message: itself when it is short, else "..." and its last 300 characters,
 * so that the reason after it (the errno text) always fits in the message. */
#define BP_FS_ABBREV 320
const char *bp_fs_abbrev(const char *path, char buf[BP_FS_ABBREV]);

/* Refuse an output path that is empty or all blanks ("-o ''" would otherwise address
 * "/points" and the like).  what names the option in the message.  Returns 0 or -1. */
int bp_fs_check_out_path(const char *path, const char *what, char *err, size_t errlen);

/* mkdir -p of dir (any length; no fixed buffer).  Returns 0 or -1 with err (the real
 * errno text: read-only file system, no space left, permission denied, ...). */
int bp_fs_mkdir_p(const char *dir, char *err, size_t errlen);

/* Open (creating when create != 0) the directory dir, then each '/'-separated component
 * of sub (NULL: none) below it without following symbolic links.  Returns a descriptor
 * (O_CLOEXEC) or -1 with err. */
int bp_fs_open_dir(const char *dir, const char *sub, int create, char *err, size_t errlen);

/* Create a new temporary for the final name `name` in dirfd: O_WRONLY|O_CREAT|O_EXCL|
 * O_NOFOLLOW|O_CLOEXEC, mode 0644 (less the umask).  Writes the temporary's name to tmp
 * (BP_FS_NAME_MAX bytes).  label: the directory as the user gave it (messages only).
 * Returns the descriptor or -1 with err. */
int bp_fs_create_temp(int dirfd, const char *label, const char *name, char *tmp,
                      char *err, size_t errlen);

/* The two steps of bp_fs_create_temp, for callers that must record the name before the
 * file exists (table.c's signal registry): a new random temporary name for `name`
 * (0, or -1 when too long), and its exclusive creation (descriptor, or -1 with errno;
 * EEXIST: draw another name). */
int bp_fs_temp_name(const char *name, char *tmp);
int bp_fs_open_temp(int dirfd, const char *tmp);

/* Check that renaming a file onto dirfd/name can succeed: the name is absent, or a
 * regular file or a symbolic link (the rename replaces the link itself, never its
 * target).  A directory or any other kind of file there is refused.  Returns 0 or -1. */
int bp_fs_check_replaceable(int dirfd, const char *label, const char *name, char *err,
                            size_t errlen);

/* Write parts[0..n) to a new temporary of dirfd/name, fsync it when do_fsync, and rename
 * it to name.  Returns 0 or -1 with err (the temporary is removed). */
int bp_fs_write_atomic(int dirfd, const char *label, const char *name,
                       const char *const *parts, int n, int do_fsync, char *err,
                       size_t errlen);

/* Read a whole regular file dirfd/name (not through a symbolic link) into buf (NUL
 * terminated).  Returns its length, or -1 (errno set; EFBIG when it does not fit). */
long bp_fs_read_small(int dirfd, const char *name, char *buf, size_t len);

/* Does `name` follow the temporary grammar ".NAME.HOST.PID.RRRRRRRR.tmp" with a NAME
 * accepted by owned(NAME, length)?  Returns 1 or 0. */
int bp_fs_is_temp_name(const char *name, int (*owned)(const char *base, size_t len));

#endif
