// ThreadSpare's members (root_locus_tracer.hpp), for the files that instantiate it where T is
// complete: root_locus_checkpoints.cpp (Tracer::CheckScratch), root_locus_separate.cpp
// (Tracer::SeparateScratch).
#pragma once

#include <memory>

#include "root_locus_tracer.hpp"

namespace locus::detail::trace {

template <class T>
std::unique_ptr<T>& ThreadSpareSlot() {
  thread_local std::unique_ptr<T> spare;
  return spare;
}

template <class T>
void ThreadSpare<T>::operator()(T* p) const {
  std::unique_ptr<T>& spare = ThreadSpareSlot<T>();
  if (spare) {
    delete p;
  } else {
    spare.reset(p);
  }
}

template <class T>
T* ThreadSpare<T>::Take() {
  std::unique_ptr<T>& spare = ThreadSpareSlot<T>();
  return spare ? spare.release() : new T;
}

}  // namespace locus::detail::trace
