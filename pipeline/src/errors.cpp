#include "stipple/pipeline/errors.hpp"

#include <cstdio>

namespace stipple::pipeline {

namespace {

std::string too_many_dots_message(double estimate, double limit) {
  char message[160];
  std::snprintf(message, sizeof message,
                "this render makes about %.3g dots, more than max_points %.3g", estimate, limit);
  return message;
}

}  // namespace

const char* setting_name(Setting setting) {
  switch (setting) {
    case Setting::rmin:
      return "rmin";
    case Setting::spacing:
      return "spacing";
    case Setting::size_by_tone:
      return "size_by_tone";
    case Setting::pen_scale:
      return "pen_scale";
    case Setting::contrast:
      return "contrast";
    case Setting::resolution:
      return "resolution";
    case Setting::dot_scale:
      return "dot_scale";
    case Setting::stroke_scale:
      return "stroke_scale";
    case Setting::dpi:
      return "dpi";
    case Setting::page_size:
      return "page_size";
    case Setting::page_margin:
      return "page_size.margin";
  }
  return "?";
}

TooManyDots::TooManyDots(double estimate, double limit)
    : InvalidArgument(too_many_dots_message(estimate, limit)), estimate_(estimate), limit_(limit) {}

}  // namespace stipple::pipeline
