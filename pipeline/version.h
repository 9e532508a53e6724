/* version: the tool version, part of every result's content hash (a new version reruns cases). */
#ifndef TV_VERSION_H
#define TV_VERSION_H
#define TV_VERSION "0.1.0"
#endif
